#include "rlnav/agents/archive.h"

#include <bit>
#include <cstring>
#include <utility>
#include <vector>

#include "internal.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/input_error.h"
#include "rlnav/nn/serialization.h"

namespace rlnav::agents {
using internal::Cat;
using internal::Key;

namespace {

constexpr std::string_view kMagic = "RLNAVCKP";

template <typename U>
void PutLe(std::string& out, U value) {
  for (std::size_t k = 0; k < sizeof(U); ++k)
    out.push_back(static_cast<char>(static_cast<unsigned char>(value >> (8 * k))));
}

template <typename U>
U GetLe(const char* p) {
  U value = 0;
  for (std::size_t k = 0; k < sizeof(U); ++k)
    value |= static_cast<U>(static_cast<unsigned char>(p[k])) << (8 * k);
  return value;
}

std::uint32_t Crc(std::string_view bytes) {
  return nn::internal::Crc32({reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()});
}

}  // namespace

void ArchiveWriter::PutBytes(std::string_view key, std::string_view bytes) {
  entries_.insert_or_assign(std::string(key), std::string(bytes));
}

void ArchiveWriter::PutInt(std::string_view key, std::int64_t value) {
  std::string bytes;
  PutLe<std::uint64_t>(bytes, static_cast<std::uint64_t>(value));
  PutBytes(key, bytes);
}

void ArchiveWriter::PutDouble(std::string_view key, double value) {
  PutDoubles(key, {&value, 1});
}

void ArchiveWriter::PutDoubles(std::string_view key, std::span<const double> values) {
  std::string bytes;
  bytes.reserve(values.size() * 8);
  for (double v : values)
    PutLe(bytes, std::bit_cast<std::uint64_t>(v));
  PutBytes(key, bytes);
}

void ArchiveWriter::PutFloats(std::string_view key, std::span<const float> values) {
  std::string bytes;
  bytes.reserve(values.size() * 4);
  for (float v : values)
    PutLe(bytes, std::bit_cast<std::uint32_t>(v));
  PutBytes(key, bytes);
}

void ArchiveWriter::PutMatrix(std::string_view key, const nn::Matrix<float>& m) {
  std::string bytes;
  PutLe<std::uint64_t>(bytes, static_cast<std::uint64_t>(m.rows()));
  PutLe<std::uint64_t>(bytes, static_cast<std::uint64_t>(m.cols()));
  for (nn::Index e = 0; e < m.size(); ++e)
    PutLe(bytes, std::bit_cast<std::uint32_t>(m.data()[e]));
  PutBytes(key, bytes);
}

void ArchiveWriter::PutParameters(std::string_view prefix,
                                  std::span<const nn::Parameter<float>* const> params) {
  for (const nn::Parameter<float>* p : params)
    PutMatrix(Key(prefix, p->name), p->value);
}

void ArchiveWriter::PutAdam(std::string_view prefix, const nn::Adam<float>& adam) {
  PutInt(Key(prefix, "step"), adam.step_count());
  for (std::size_t k = 0; k < adam.first_moments().size(); ++k) {
    PutMatrix(Key(prefix, Cat({"m", std::to_string(k)})), adam.first_moments()[k]);
    PutMatrix(Key(prefix, Cat({"v", std::to_string(k)})), adam.second_moments()[k]);
  }
}

std::string ArchiveWriter::Bytes() const {
  std::string out(kMagic);
  PutLe<std::uint32_t>(out, kArchiveVersion);
  PutLe<std::uint32_t>(out, static_cast<std::uint32_t>(entries_.size()));
  for (const auto& [key, value] : entries_) {
    PutLe<std::uint32_t>(out, static_cast<std::uint32_t>(key.size()));
    out += key;
    PutLe<std::uint64_t>(out, static_cast<std::uint64_t>(value.size()));
    out += value;
  }
  PutLe<std::uint32_t>(out, Crc(out));
  return out;
}

void ArchiveWriter::Save(const std::filesystem::path& path) const {
  WriteFileAtomically(path, Bytes());
}

ArchiveReader ArchiveReader::Load(const std::filesystem::path& path) {
  std::string bytes;
  try {
    bytes = ReadTextFile(path);
  } catch (const InputError& e) {
    throw CheckpointError(e.what());
  }
  return Parse(bytes, path.string());
}

ArchiveReader ArchiveReader::Parse(std::string_view bytes, std::string name) {
  ArchiveReader reader;
  reader.name_ = std::move(name);
  auto fail = [&](const std::string& what) { throw CheckpointError(reader.name_ + ": " + what); };
  if (bytes.size() < kMagic.size() + 12 || bytes.substr(0, kMagic.size()) != kMagic) {
    fail("not an rlnav checkpoint archive (bad magic or truncated)");
  }
  const std::size_t end = bytes.size() - 4;
  const auto stored = GetLe<std::uint32_t>(bytes.data() + end);
  if (Crc(bytes.substr(0, end)) != stored) fail("checksum mismatch (file is corrupted)");
  const char* p = bytes.data();
  const auto version = GetLe<std::uint32_t>(p + 8);
  if (version != kArchiveVersion) {
    fail("unsupported archive version " + std::to_string(version));
  }
  const auto count = GetLe<std::uint32_t>(p + 12);
  std::size_t pos = 16;
  for (std::uint32_t k = 0; k < count; ++k) {
    if (end - pos < 4) fail("truncated entry table");
    const auto key_size = GetLe<std::uint32_t>(p + pos);
    pos += 4;
    if (end - pos < key_size + 8ull) fail("truncated entry table");
    std::string key(p + pos, key_size);
    pos += key_size;
    const auto value_size = GetLe<std::uint64_t>(p + pos);
    pos += 8;
    if (end - pos < value_size) fail("truncated entry '" + key + "'");
    reader.entries_.emplace(std::move(key), std::string(p + pos, value_size));
    pos += value_size;
  }
  if (pos != end) fail("unexpected bytes after the last entry");
  return reader;
}

void ArchiveReader::Fail(std::string_view key, const std::string& what) const {
  std::string message = name_;
  message += ": entry '";
  message += key;
  message += "': ";
  message += what;
  throw CheckpointError(message);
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
  return static_cast<std::int64_t>(GetLe<std::uint64_t>(bytes.data()));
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
  const std::string& bytes = GetBytes(key);
  if (bytes.size() != out.size() * 8) {
    Fail(key, "expected " + std::to_string(out.size()) + " doubles, found " +
                  std::to_string(bytes.size() / 8));
  }
  for (std::size_t k = 0; k < out.size(); ++k)
    out[k] = std::bit_cast<double>(GetLe<std::uint64_t>(bytes.data() + 8 * k));
}

void ArchiveReader::GetFloats(std::string_view key, std::span<float> out) const {
  const std::string& bytes = GetBytes(key);
  if (bytes.size() != out.size() * 4) {
    Fail(key, "expected " + std::to_string(out.size()) + " floats, found " +
                  std::to_string(bytes.size() / 4));
  }
  for (std::size_t k = 0; k < out.size(); ++k)
    out[k] = std::bit_cast<float>(GetLe<std::uint32_t>(bytes.data() + 4 * k));
}

void ArchiveReader::GetMatrix(std::string_view key, nn::Matrix<float>& m) const {
  const std::string& bytes = GetBytes(key);
  if (bytes.size() < 16) Fail(key, "truncated matrix");
  const auto rows = static_cast<nn::Index>(GetLe<std::uint64_t>(bytes.data()));
  const auto cols = static_cast<nn::Index>(GetLe<std::uint64_t>(bytes.data() + 8));
  if (m.size() != 0 && (m.rows() != rows || m.cols() != cols)) {
    Fail(key, "shape mismatch: file has " + std::to_string(rows) + "x" + std::to_string(cols) +
                  ", expected " + std::to_string(m.rows()) + "x" + std::to_string(m.cols()));
  }
  if (bytes.size() != 16 + static_cast<std::size_t>(rows * cols) * 4) Fail(key, "size mismatch");
  m.resize(rows, cols);
  for (nn::Index e = 0; e < m.size(); ++e)
    m.data()[e] = std::bit_cast<float>(GetLe<std::uint32_t>(bytes.data() + 16 + 4 * e));
}

void ArchiveReader::GetParameters(std::string_view prefix,
                                  std::span<nn::Parameter<float>* const> params) const {
  // Decode into copies first, so a failure leaves the network unchanged.
  std::vector<nn::Matrix<float>> values;
  values.reserve(params.size());
  for (const nn::Parameter<float>* p : params) {
    values.push_back(p->value);
    GetMatrix(Key(prefix, p->name), values.back());
  }
  for (std::size_t k = 0; k < params.size(); ++k)
    params[k]->value = std::move(values[k]);
}

void ArchiveReader::GetAdam(std::string_view prefix, nn::Adam<float>& adam) const {
  const std::size_t n = adam.first_moments().size();
  std::vector<nn::Matrix<float>> first(n);
  std::vector<nn::Matrix<float>> second(n);
  for (std::size_t k = 0; k < n; ++k) {
    first[k] = adam.first_moments()[k];
    second[k] = adam.second_moments()[k];
    GetMatrix(Key(prefix, Cat({"m", std::to_string(k)})), first[k]);
    GetMatrix(Key(prefix, Cat({"v", std::to_string(k)})), second[k]);
  }
  adam.RestoreState(GetInt(Key(prefix, "step")), first, second);
}

}  // namespace rlnav::agents
