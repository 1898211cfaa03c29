#include "rlnav/io/archive.h"

#include <utility>

#include "rlnav/io/binary.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/input_error.h"
#include "rlnav/io/text.h"

namespace rlnav {
namespace {

constexpr std::string_view kMagic = "RLNAVCKP";

}  // namespace

std::string ArchiveKey(std::string_view prefix, std::string_view name) {
  std::string key(prefix);
  key += '/';
  key += name;
  return key;
}

void ArchiveWriter::PutBytes(std::string_view key, std::string_view bytes) {
  entries_.insert_or_assign(std::string(key), std::string(bytes));
}

void ArchiveWriter::PutInt(std::string_view key, std::int64_t value) {
  BinaryWriter bytes;
  bytes.U64(static_cast<std::uint64_t>(value));
  PutBytes(key, bytes.bytes());
}

void ArchiveWriter::PutDouble(std::string_view key, double value) {
  PutDoubles(key, {&value, 1});
}

void ArchiveWriter::PutDoubles(std::string_view key, std::span<const double> values) {
  PutValues(key, values);
}

void ArchiveWriter::PutFloats(std::string_view key, std::span<const float> values) {
  PutValues(key, values);
}

template <typename T>
void ArchiveWriter::PutValues(std::string_view key, std::span<const T> values) {
  BinaryWriter bytes;
  bytes.Reserve(values.size() * sizeof(T));
  for (T v : values) {
    if constexpr (sizeof(T) == 8) {
      bytes.F64(v);
    } else {
      bytes.F32(v);
    }
  }
  PutBytes(key, bytes.bytes());
}

std::string ArchiveWriter::Bytes() const {
  BinaryWriter out;
  out.Bytes(kMagic);
  out.U32(kArchiveVersion);
  out.U32(static_cast<std::uint32_t>(entries_.size()));
  for (const auto& [key, value] : entries_) {
    out.U32(static_cast<std::uint32_t>(key.size()));
    out.Bytes(key);
    out.U64(static_cast<std::uint64_t>(value.size()));
    out.Bytes(value);
  }
  out.AppendCrc32();
  return std::move(out).Take();
}

void ArchiveWriter::Save(const std::filesystem::path& path) const {
  WriteFileAtomically(path, Bytes());
}

ArchiveReader ArchiveReader::Load(const std::filesystem::path& path) {
  std::string bytes;
  try {
    bytes = ReadTextFile(path);
  } catch (const InputError& e) {
    throw ArchiveError(e.what());
  }
  return Parse(bytes, path.string());
}

ArchiveReader ArchiveReader::Parse(std::string_view bytes, std::string name) {
  ArchiveReader reader;
  reader.name_ = std::move(name);
  auto fail = [&](const std::string& what) { throw ArchiveError(reader.name_ + ": " + what); };
  if (bytes.size() < kMagic.size() + 12 || bytes.substr(0, kMagic.size()) != kMagic) {
    fail("not an rlnav checkpoint archive (bad magic or truncated)");
  }
  if (!Crc32TrailerMatches(bytes)) fail("checksum mismatch (file is corrupted)");
  BinaryReader in(bytes.substr(0, bytes.size() - 4));
  in.Skip(kMagic.size());
  const std::uint32_t version = in.U32();
  if (version != kArchiveVersion) {
    fail("unsupported archive version " + std::to_string(version));
  }
  const std::uint32_t count = in.U32();
  for (std::uint32_t k = 0; k < count; ++k) {
    if (in.remaining() < 4) fail("truncated entry table");
    const std::uint32_t key_size = in.U32();
    if (in.remaining() < key_size + 8ull) fail("truncated entry table");
    std::string key(in.Bytes(key_size));
    const std::uint64_t value_size = in.U64();
    if (in.remaining() < value_size) fail("truncated entry " + QuoteExcerpt(key));
    reader.entries_.emplace(std::move(key), std::string(in.Bytes(value_size)));
  }
  if (in.remaining() != 0) fail("unexpected bytes after the last entry");
  return reader;
}

void ArchiveReader::Fail(std::string_view key, const std::string& what) const {
  std::string message = name_;
  message += ": entry '";
  message += key;
  message += "': ";
  message += what;
  throw ArchiveError(message);
}

bool ArchiveReader::Has(std::string_view key) const {
  return entries_.find(key) != entries_.end();
}

const std::string& ArchiveReader::GetBytes(std::string_view key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) Fail(key, "missing");
  return it->second;
}

std::int64_t ArchiveReader::GetInt(std::string_view key) const {
  const std::string& bytes = GetBytes(key);
  if (bytes.size() != 8) Fail(key, "expected an 8-byte integer");
  return static_cast<std::int64_t>(LoadU64(bytes.data()));
}

double ArchiveReader::GetDouble(std::string_view key) const {
  double value = 0.0;
  GetDoubles(key, {&value, 1});
  return value;
}

std::size_t ArchiveReader::DoubleCount(std::string_view key) const {
  return GetBytes(key).size() / 8;
}

void ArchiveReader::GetDoubles(std::string_view key, std::span<double> out) const {
  GetValues(key, out, "doubles");
}

void ArchiveReader::GetFloats(std::string_view key, std::span<float> out) const {
  GetValues(key, out, "floats");
}

template <typename T>
void ArchiveReader::GetValues(std::string_view key, std::span<T> out, const char* what) const {
  const std::string& bytes = GetBytes(key);
  if (bytes.size() != out.size() * sizeof(T)) {
    Fail(key, "expected " + std::to_string(out.size()) + " " + what + ", found " +
                  std::to_string(bytes.size() / sizeof(T)));
  }
  BinaryReader in(bytes);
  for (T& v : out) {
    if constexpr (sizeof(T) == 8) {
      v = in.F64();
    } else {
      v = in.F32();
    }
  }
}

}  // namespace rlnav
