// Checkpoint archives: a flat list of named binary entries in one file, written atomically and
// protected by a CRC-32, so a partial or corrupted checkpoint is rejected instead of resumed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "rlnav/nn/optimizer.h"
#include "rlnav/nn/types.h"

namespace rlnav::agents {

/// A checkpoint or policy file could not be read as what it claims to be (missing, truncated,
/// checksum mismatch, wrong kind, missing entry, shape mismatch). The message names the file.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Current version of the archive format (docs/agents.md, "Checkpoint format").
inline constexpr std::uint32_t kArchiveVersion = 1;

/// Collects named entries; Save writes them. Layout: magic "RLNAVCKP", u32 version, u32 entry
/// count, per entry (u32 key length, key, u64 value length, value), u32 CRC-32 of everything
/// before it. All integers little-endian; floats as their IEEE bit patterns.
class ArchiveWriter {
 public:
  void PutBytes(std::string_view key, std::string_view bytes);
  void PutString(std::string_view key, std::string_view text) { PutBytes(key, text); }
  void PutInt(std::string_view key, std::int64_t value);
  void PutDouble(std::string_view key, double value);
  void PutDoubles(std::string_view key, std::span<const double> values);
  void PutFloats(std::string_view key, std::span<const float> values);
  /// Shape and values of `m`.
  void PutMatrix(std::string_view key, const nn::Matrix<float>& m);
  /// Every parameter value under "<prefix>/<name>".
  void PutParameters(std::string_view prefix, std::span<const nn::Parameter<float>* const> params);
  /// Step count and moments of `adam` under "<prefix>/step", "<prefix>/m<k>", "<prefix>/v<k>".
  void PutAdam(std::string_view prefix, const nn::Adam<float>& adam);
  /// The serialized archive.
  std::string Bytes() const;
  /// Writes Bytes() to `path` atomically (temporary file, fsync, rename).
  void Save(const std::filesystem::path& path) const;

 private:
  std::map<std::string, std::string, std::less<>> entries_;
};

/// Reads an archive; every getter throws CheckpointError naming the file and the key if the
/// entry is missing or has the wrong size or shape.
class ArchiveReader {
 public:
  /// Reads and verifies `path` (magic, version, size, CRC-32).
  static ArchiveReader Load(const std::filesystem::path& path);
  /// Parses `bytes`; `name` is used in messages.
  static ArchiveReader Parse(std::string_view bytes, std::string name);

  bool Has(std::string_view key) const;
  const std::string& GetBytes(std::string_view key) const;
  const std::string& GetString(std::string_view key) const { return GetBytes(key); }
  std::int64_t GetInt(std::string_view key) const;
  double GetDouble(std::string_view key) const;
  void GetDoubles(std::string_view key, std::span<double> out) const;
  /// Number of doubles stored under `key`.
  std::size_t DoubleCount(std::string_view key) const;
  void GetFloats(std::string_view key, std::span<float> out) const;
  /// Reads a matrix; if `m` is non-empty its shape must match, otherwise it is resized.
  void GetMatrix(std::string_view key, nn::Matrix<float>& m) const;
  /// Reads every parameter (names and shapes must match what PutParameters wrote).
  void GetParameters(std::string_view prefix, std::span<nn::Parameter<float>* const> params) const;
  void GetAdam(std::string_view prefix, nn::Adam<float>& adam) const;
  const std::string& name() const { return name_; }

 private:
  [[noreturn]] void Fail(std::string_view key, const std::string& what) const;
  std::string name_;
  std::map<std::string, std::string, std::less<>> entries_;
};

}  // namespace rlnav::agents
