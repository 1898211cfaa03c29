// Byte-level plumbing of the binary file formats (the .rlnn parameter file, the optimiser state
// file and the named-entry archive of policies and checkpoints): little-endian integers, IEEE
// bit patterns and the CRC-32 that every one of them ends with.
#pragma once

#include <bit>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

namespace rlnav {

/// CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF) of
/// `bytes`, continuing from `crc` (0 to start). Crc32("123456789") == 0xCBF43926.
std::uint32_t Crc32(std::string_view bytes, std::uint32_t crc = 0);

/// Builds a binary file in memory: every integer little-endian, every float its IEEE bit pattern.
class BinaryWriter {
 public:
  void U32(std::uint32_t value) { Put(value); }
  void U64(std::uint64_t value) { Put(value); }
  void F32(float value) { Put(std::bit_cast<std::uint32_t>(value)); }
  void F64(double value) { Put(std::bit_cast<std::uint64_t>(value)); }
  void Bytes(std::string_view bytes) { bytes_ += bytes; }
  /// Overwrites the 8 bytes at `offset` with `value` (a size known only at the end).
  void PatchU64(std::size_t offset, std::uint64_t value);
  /// Appends the CRC-32 of everything written so far (the trailer of every rlnav binary file).
  void AppendCrc32() { U32(Crc32(bytes_)); }
  void Reserve(std::size_t bytes) { bytes_.reserve(bytes); }

  std::size_t size() const { return bytes_.size(); }
  const std::string& bytes() const { return bytes_; }
  std::string Take() && { return std::move(bytes_); }

 private:
  template <typename U>
  void Put(U value) {
    for (std::size_t k = 0; k < sizeof(U); ++k)
      bytes_.push_back(static_cast<char>(static_cast<unsigned char>(value >> (8 * k))));
  }

  std::string bytes_;
};

/// Reads what BinaryWriter wrote, front to back. The caller checks remaining() before each read
/// (its message knows what is being read); a read past the end is a logic error and throws
/// std::out_of_range.
class BinaryReader {
 public:
  explicit BinaryReader(std::string_view bytes) : bytes_(bytes) {}

  std::uint32_t U32() { return Get<std::uint32_t>(); }
  std::uint64_t U64() { return Get<std::uint64_t>(); }
  float F32() { return std::bit_cast<float>(Get<std::uint32_t>()); }
  double F64() { return std::bit_cast<double>(Get<std::uint64_t>()); }
  std::string_view Bytes(std::size_t n);
  void Skip(std::size_t n) { Bytes(n); }

  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }

 private:
  template <typename U>
  U Get() {
    const std::string_view b = Bytes(sizeof(U));
    U value = 0;
    for (std::size_t k = 0; k < sizeof(U); ++k)
      value |= static_cast<U>(static_cast<unsigned char>(b[k])) << (8 * k);
    return value;
  }

  std::string_view bytes_;
  std::size_t pos_ = 0;
};

/// The little-endian u32 or u64 at `p` (fixed header fields read out of order).
std::uint32_t LoadU32(const char* p);
std::uint64_t LoadU64(const char* p);

/// True if the last 4 bytes of `file` are the CRC-32 of the bytes before them (false if `file`
/// is shorter than 4 bytes). `*stored` and `*computed`, if given, receive both values.
bool Crc32TrailerMatches(std::string_view file, std::uint32_t* stored = nullptr,
                         std::uint32_t* computed = nullptr);

}  // namespace rlnav
