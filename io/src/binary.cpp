#include "rlnav/io/binary.h"

#include <array>
#include <stdexcept>

namespace rlnav {

std::uint32_t Crc32(std::string_view bytes, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k)
        c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (char b : bytes)
    crc = table[(crc ^ static_cast<unsigned char>(b)) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

void BinaryWriter::PatchU64(std::size_t offset, std::uint64_t value) {
  if (offset > bytes_.size() || bytes_.size() - offset < 8) {
    throw std::out_of_range("BinaryWriter::PatchU64: offset " + std::to_string(offset) +
                            " is not 8 bytes before the end of " + std::to_string(bytes_.size()));
  }
  for (std::size_t k = 0; k < 8; ++k)
    bytes_[offset + k] = static_cast<char>(static_cast<unsigned char>(value >> (8 * k)));
}

std::string_view BinaryReader::Bytes(std::size_t n) {
  if (n > remaining()) {
    throw std::out_of_range("BinaryReader: read of " + std::to_string(n) + " bytes at offset " +
                            std::to_string(pos_) + " with " + std::to_string(remaining()) +
                            " left");
  }
  const std::string_view out = bytes_.substr(pos_, n);
  pos_ += n;
  return out;
}

std::uint32_t LoadU32(const char* p) {
  return BinaryReader({p, 4}).U32();
}

std::uint64_t LoadU64(const char* p) {
  return BinaryReader({p, 8}).U64();
}

bool Crc32TrailerMatches(std::string_view file, std::uint32_t* stored, std::uint32_t* computed) {
  if (file.size() < 4) return false;
  const std::uint32_t s = LoadU32(file.data() + file.size() - 4);
  const std::uint32_t c = Crc32(file.substr(0, file.size() - 4));
  if (stored != nullptr) *stored = s;
  if (computed != nullptr) *computed = c;
  return s == c;
}

}  // namespace rlnav
