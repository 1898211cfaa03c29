// The named-entry archive: a flat, sorted list of named binary entries in one file, written
// atomically and protected by a CRC-32, so that a partial or corrupted file is rejected instead of
// used. Policy files (.policy) and training checkpoints (.rlckpt) are archives; the entries of
// networks and optimisers are nn's (rlnav/nn/serialization.h). docs/agents.md, "Checkpoint
// format", lists the entries.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rlnav {

/// An archive could not be read as what it claims to be (missing, truncated, checksum mismatch,
/// wrong kind, missing entry, wrong size or shape). The message names the file and the entry.
class ArchiveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "<prefix>/<name>": how the entries of one part of an archive are named ("agent/actor/0.w").
std::string ArchiveKey(std::string_view prefix, std::string_view name);

/// Current version of the archive format.
inline constexpr std::uint32_t kArchiveVersion = 1;

/// Collects named entries; Save writes them. Layout: magic "RLNAVCKP", u32 version, u32 entry
/// count, per entry in key order (u32 key length, key, u64 value length, value), u32 CRC-32 of
/// everything before it. All integers little-endian; floats as their IEEE bit patterns.
class ArchiveWriter {
 public:
  /// Adds (or replaces) the entry `key`.
  void PutBytes(std::string_view key, std::string_view bytes);
  void PutString(std::string_view key, std::string_view text) { PutBytes(key, text); }
  /// 8 bytes, two's complement.
  void PutInt(std::string_view key, std::int64_t value);
  void PutDouble(std::string_view key, double value);
  /// 8 bytes per value.
  void PutDoubles(std::string_view key, std::span<const double> values);
  /// 4 bytes per value.
  void PutFloats(std::string_view key, std::span<const float> values);
  /// The serialized archive.
  std::string Bytes() const;
  /// Writes Bytes() to `path` with WriteFileAtomically.
  void Save(const std::filesystem::path& path) const;

 private:
  template <typename T>
  void PutValues(std::string_view key, std::span<const T> values);

  std::map<std::string, std::string, std::less<>> entries_;
};

/// Reads an archive; every getter throws ArchiveError naming the file and the key if the entry
/// is missing or has the wrong size.
class ArchiveReader {
 public:
  /// Reads and verifies `path` (magic, version, entry table, CRC-32).
  static ArchiveReader Load(const std::filesystem::path& path);
  /// Parses `bytes`; `name` is used in messages.
  static ArchiveReader Parse(std::string_view bytes, std::string name);

  bool Has(std::string_view key) const;
  const std::string& GetBytes(std::string_view key) const;
  const std::string& GetString(std::string_view key) const { return GetBytes(key); }
  std::int64_t GetInt(std::string_view key) const;
  double GetDouble(std::string_view key) const;
  /// Exactly out.size() doubles.
  void GetDoubles(std::string_view key, std::span<double> out) const;
  /// Number of doubles stored under `key`.
  std::size_t DoubleCount(std::string_view key) const;
  /// Exactly out.size() floats.
  void GetFloats(std::string_view key, std::span<float> out) const;
  /// The file name given to Load or Parse.
  const std::string& name() const { return name_; }

  /// Throws ArchiveError "<name>: entry '<key>': <what>" (for readers of typed entries).
  [[noreturn]] void Fail(std::string_view key, const std::string& what) const;

 private:
  template <typename T>
  void GetValues(std::string_view key, std::span<T> out, const char* what) const;

  std::string name_;
  std::map<std::string, std::string, std::less<>> entries_;
};

}  // namespace rlnav
