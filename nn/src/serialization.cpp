#include "rlnav/nn/serialization.h"

#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "check.h"
#include "rlnav/io/binary.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/input_error.h"
#include "rlnav/io/text.h"

namespace rlnav::nn {
namespace {

// Both files (docs/nn.md): a 32-byte header (magic, u32 version, u32 scalar bytes, u64 file size,
// u32 parameter count, u32 reserved), the body, a CRC-32 trailer. Little-endian.
constexpr std::string_view kParameterMagic{"RLNAVNN\0", 8};
constexpr std::string_view kOptimizerMagic{"RLNAVOPT", 8};
constexpr std::size_t kHeaderBytes = 32;
constexpr std::size_t kTrailerBytes = 4;
constexpr std::size_t kSizeOffset = 16;

template <typename T>
constexpr const char* ScalarName() {
  return sizeof(T) == 4 ? "float32" : "float64";
}

std::string ScalarNameFromCode(std::uint32_t code) {
  if (code == 4) return "float32";
  if (code == 8) return "float64";
  return "unknown scalar code " + std::to_string(code);
}

std::string Hex(std::uint32_t v) {
  std::ostringstream out;
  out << "0x" << std::hex << v;
  return out.str();
}

[[noreturn]] void Fail(const char* op, const std::filesystem::path& path, const std::string& what) {
  throw SerializationError(std::string(op) + "('" + path.string() + "'): " + what);
}

template <typename T>
void PutScalar(BinaryWriter& out, T value) {
  if constexpr (sizeof(T) == 4) {
    out.F32(value);
  } else {
    out.F64(value);
  }
}

template <typename T>
T GetScalar(BinaryReader& in) {
  if constexpr (sizeof(T) == 4) {
    return in.F32();
  } else {
    return in.F64();
  }
}

// What the two file kinds differ in, for the header and its messages.
struct FileKind {
  const char* op;           // "LoadParameters", named in every message
  std::string_view magic;   // 8 bytes
  const char* description;  // "an rlnav parameter file"
  const char* owner;        // "network" or "optimiser" in mismatch messages
  std::uint32_t version;
  std::size_t fixed_body;  // bytes after the header that every file has
  std::size_t matrices;    // matrices per parameter record: the value, or Adam's two moments
};

constexpr FileKind kParameterFile{"LoadParameters",
                                  kParameterMagic,
                                  "an rlnav parameter file",
                                  "network",
                                  kParameterFileVersion,
                                  0,
                                  1};
constexpr FileKind kOptimizerFile{"LoadAdamState",
                                  kOptimizerMagic,
                                  "an rlnav optimiser state file",
                                  "optimiser",
                                  kOptimizerFileVersion,
                                  8,  // the step count
                                  2};

template <typename T>
BinaryWriter BeginFile(const FileKind& kind, std::size_t count) {
  BinaryWriter out;
  out.Bytes(kind.magic);
  out.U32(kind.version);
  out.U32(sizeof(T));
  out.U64(0);  // file size, patched by EndFile
  out.U32(static_cast<std::uint32_t>(count));
  out.U32(0);  // reserved
  RLNAV_NN_ASSERT(out.size() == kHeaderBytes);
  return out;
}

void EndFile(BinaryWriter& out, const char* op, const std::filesystem::path& path) {
  out.PatchU64(kSizeOffset, out.size() + kTrailerBytes);
  out.AppendCrc32();
  // A refused target (a FIFO, a device) stays an InputError; I/O errors become
  // SerializationErrors.
  try {
    WriteFileAtomically(path, out.bytes());
  } catch (const std::system_error& e) {
    Fail(op, path, e.what());
  }
}

void PutNameAndShape(BinaryWriter& out, const std::string& name, Index rows, Index cols) {
  out.U32(static_cast<std::uint32_t>(name.size()));
  out.Bytes(name);
  out.U64(static_cast<std::uint64_t>(rows));
  out.U64(static_cast<std::uint64_t>(cols));
}

// Reads `path` and checks its header and trailer against `kind`, T and `count`; returns the
// file's bytes and where its trailer starts.
template <typename T>
std::pair<std::string, std::size_t> OpenFile(const FileKind& kind,
                                             const std::filesystem::path& path, std::size_t count) {
  std::string bytes;
  try {
    bytes = ReadTextFile(path);
  } catch (const InputError& e) {
    Fail(kind.op, path, e.detail());
  }
  const std::size_t size = bytes.size();
  const std::size_t minimum = kHeaderBytes + kind.fixed_body + kTrailerBytes;
  if (size < minimum) {
    Fail(kind.op, path,
         "truncated: file has " + std::to_string(size) + " bytes, less than the " +
             std::to_string(minimum) + "-byte header and checksum");
  }
  if (std::string_view(bytes).substr(0, kind.magic.size()) != kind.magic) {
    Fail(kind.op, path, std::string("bad magic: not ") + kind.description);
  }
  const char* p = bytes.data();
  const std::uint32_t version = LoadU32(p + 8);
  if (version != kind.version) {
    Fail(kind.op, path,
         "unsupported format version " + std::to_string(version) + " (this build reads version " +
             std::to_string(kind.version) + ")");
  }
  const std::uint64_t declared = LoadU64(p + kSizeOffset);
  if (declared != size) {
    Fail(kind.op, path,
         (size < declared ? "truncated: header declares " : "size mismatch: header declares ") +
             std::to_string(declared) + " bytes, file has " + std::to_string(size));
  }
  std::uint32_t stored = 0;
  std::uint32_t computed = 0;
  if (!Crc32TrailerMatches(bytes, &stored, &computed)) {
    Fail(kind.op, path,
         "checksum mismatch: stored " + Hex(stored) + ", computed " + Hex(computed) +
             " (file is corrupted)");
  }
  const std::uint32_t scalar = LoadU32(p + 12);
  if (scalar != sizeof(T)) {
    Fail(kind.op, path,
         "scalar type mismatch: file holds " + ScalarNameFromCode(scalar) + ", " + kind.owner +
             " uses " + ScalarName<T>());
  }
  const std::uint32_t file_count = LoadU32(p + 24);
  if (file_count != count) {
    Fail(kind.op, path,
         "parameter count mismatch: file has " + std::to_string(file_count) + ", " + kind.owner +
             " has " + std::to_string(count));
  }
  return {std::move(bytes), size - kTrailerBytes};
}

// Reads one parameter record's name and shape and checks them against `target`.
template <typename T>
void ReadNameAndShape(BinaryReader& in, const FileKind& kind, const std::filesystem::path& path,
                      std::size_t k, const Parameter<T>& target) {
  auto need = [&](std::size_t n, const char* what) {
    if (n > in.remaining()) {
      Fail(kind.op, path,
           "corrupt: " + std::string(what) + " of parameter " + std::to_string(k) +
               " extends past the end of the data");
    }
  };
  need(4, "name length");
  const std::uint32_t name_size = in.U32();
  need(name_size, "name");
  const std::string name(in.Bytes(name_size));
  if (name != target.name) {
    Fail(kind.op, path,
         "parameter " + std::to_string(k) + " name mismatch: file has " + QuoteExcerpt(name) +
             ", " + kind.owner + " has " + Quote(target.name));
  }
  need(16, "shape");
  const std::uint64_t rows = in.U64();
  const std::uint64_t cols = in.U64();
  if (rows != static_cast<std::uint64_t>(target.value.rows()) ||
      cols != static_cast<std::uint64_t>(target.value.cols())) {
    Fail(kind.op, path,
         "shape mismatch for parameter " + std::to_string(k) + " '" + name + "': file has (" +
             std::to_string(rows) + " x " + std::to_string(cols) + "), " + kind.owner + " has " +
             internal::ShapeString(target.value.rows(), target.value.cols()));
  }
  need(kind.matrices * static_cast<std::size_t>(target.value.size()) * sizeof(T), "values");
}

template <typename T>
void ReadMatrix(BinaryReader& in, const Parameter<T>& target, Matrix<T>* out) {
  out->resize(target.value.rows(), target.value.cols());
  for (Index e = 0; e < out->size(); ++e)
    out->data()[e] = GetScalar<T>(in);
}

}  // namespace

template <typename T>
void SaveParameters(std::span<const Parameter<T>* const> params,
                    const std::filesystem::path& path) {
  BinaryWriter out = BeginFile<T>(kParameterFile, params.size());
  for (const Parameter<T>* p : params) {
    PutNameAndShape(out, p->name, p->value.rows(), p->value.cols());
    for (Index k = 0; k < p->value.size(); ++k)
      PutScalar(out, p->value.data()[k]);
  }
  EndFile(out, "SaveParameters", path);
}

template <typename T>
void LoadParameters(std::span<Parameter<T>* const> params, const std::filesystem::path& path) {
  const auto [bytes, end] = OpenFile<T>(kParameterFile, path, params.size());
  BinaryReader in(std::string_view(bytes).substr(0, end));
  in.Skip(kHeaderBytes);
  // Decode everything before touching the network, so a failed load leaves it unchanged.
  std::vector<Matrix<T>> values(params.size());
  for (std::size_t k = 0; k < params.size(); ++k) {
    ReadNameAndShape(in, kParameterFile, path, k, *params[k]);
    ReadMatrix(in, *params[k], &values[k]);
  }
  if (in.remaining() != 0) {
    Fail(kParameterFile.op, path,
         "corrupt: " + std::to_string(in.remaining()) +
             " unexpected bytes after the last parameter");
  }
  for (std::size_t k = 0; k < params.size(); ++k)
    params[k]->value = std::move(values[k]);
}

template <typename T>
void SaveAdamState(const Adam<T>& adam, std::span<const Parameter<T>* const> params,
                   const std::filesystem::path& path) {
  if (adam.first_moments().size() != params.size()) {
    Fail("SaveAdamState", path,
         "optimiser has " + std::to_string(adam.first_moments().size()) +
             " moment matrices, parameter list has " + std::to_string(params.size()));
  }
  BinaryWriter out = BeginFile<T>(kOptimizerFile, params.size());
  out.U64(static_cast<std::uint64_t>(adam.step_count()));
  for (std::size_t k = 0; k < params.size(); ++k) {
    const Parameter<T>* p = params[k];
    PutNameAndShape(out, p->name, p->value.rows(), p->value.cols());
    for (const Matrix<T>* moment : {&adam.first_moments()[k], &adam.second_moments()[k]}) {
      RLNAV_NN_ASSERT(moment->rows() == p->value.rows() && moment->cols() == p->value.cols());
      for (Index e = 0; e < moment->size(); ++e)
        PutScalar(out, moment->data()[e]);
    }
  }
  EndFile(out, "SaveAdamState", path);
}

template <typename T>
void LoadAdamState(Adam<T>& adam, std::span<const Parameter<T>* const> params,
                   const std::filesystem::path& path) {
  const auto [bytes, end] = OpenFile<T>(kOptimizerFile, path, params.size());
  BinaryReader in(std::string_view(bytes).substr(0, end));
  in.Skip(kHeaderBytes);
  const std::uint64_t step = in.U64();
  std::vector<Matrix<T>> first(params.size());
  std::vector<Matrix<T>> second(params.size());
  for (std::size_t k = 0; k < params.size(); ++k) {
    ReadNameAndShape(in, kOptimizerFile, path, k, *params[k]);
    ReadMatrix(in, *params[k], &first[k]);
    ReadMatrix(in, *params[k], &second[k]);
  }
  if (in.remaining() != 0) {
    Fail(kOptimizerFile.op, path,
         "corrupt: " + std::to_string(in.remaining()) +
             " unexpected bytes after the last parameter");
  }
  try {
    adam.RestoreState(static_cast<std::int64_t>(step), first, second);
  } catch (const std::invalid_argument& e) {
    Fail(kOptimizerFile.op, path, e.what());
  }
}

template void SaveAdamState<float>(const Adam<float>&, std::span<const Parameter<float>* const>,
                                   const std::filesystem::path&);
template void SaveAdamState<double>(const Adam<double>&, std::span<const Parameter<double>* const>,
                                    const std::filesystem::path&);
template void LoadAdamState<float>(Adam<float>&, std::span<const Parameter<float>* const>,
                                   const std::filesystem::path&);
template void LoadAdamState<double>(Adam<double>&, std::span<const Parameter<double>* const>,
                                    const std::filesystem::path&);

template void SaveParameters<float>(std::span<const Parameter<float>* const>,
                                    const std::filesystem::path&);
template void SaveParameters<double>(std::span<const Parameter<double>* const>,
                                     const std::filesystem::path&);
template void LoadParameters<float>(std::span<Parameter<float>* const>,
                                    const std::filesystem::path&);
template void LoadParameters<double>(std::span<Parameter<double>* const>,
                                     const std::filesystem::path&);

// --- archive entries ---

namespace {

std::string MomentKey(std::string_view prefix, char which, std::size_t k) {
  std::string name(1, which);
  name += std::to_string(k);
  return ArchiveKey(prefix, name);
}

}  // namespace

void PutMatrix(ArchiveWriter& out, std::string_view key, const Matrix<float>& m) {
  BinaryWriter bytes;
  bytes.Reserve(16 + 4 * static_cast<std::size_t>(m.size()));
  bytes.U64(static_cast<std::uint64_t>(m.rows()));
  bytes.U64(static_cast<std::uint64_t>(m.cols()));
  for (Index e = 0; e < m.size(); ++e)
    bytes.F32(m.data()[e]);
  out.PutBytes(key, bytes.bytes());
}

void GetMatrix(const ArchiveReader& in, std::string_view key, Matrix<float>& m) {
  const std::string& bytes = in.GetBytes(key);
  if (bytes.size() < 16) in.Fail(key, "truncated matrix");
  BinaryReader r(bytes);
  const auto rows = static_cast<Index>(r.U64());
  const auto cols = static_cast<Index>(r.U64());
  if (m.size() != 0 && (m.rows() != rows || m.cols() != cols)) {
    in.Fail(key, "shape mismatch: file has " + std::to_string(rows) + "x" + std::to_string(cols) +
                     ", expected " + std::to_string(m.rows()) + "x" + std::to_string(m.cols()));
  }
  if (r.remaining() != static_cast<std::size_t>(rows * cols) * 4) in.Fail(key, "size mismatch");
  m.resize(rows, cols);
  for (Index e = 0; e < m.size(); ++e)
    m.data()[e] = r.F32();
}

void PutParameters(ArchiveWriter& out, std::string_view prefix,
                   std::span<const Parameter<float>* const> params) {
  for (const Parameter<float>* p : params)
    PutMatrix(out, ArchiveKey(prefix, p->name), p->value);
}

void GetParameters(const ArchiveReader& in, std::string_view prefix,
                   std::span<Parameter<float>* const> params) {
  // Decode into copies first, so a failure leaves the network unchanged.
  std::vector<Matrix<float>> values;
  values.reserve(params.size());
  for (const Parameter<float>* p : params) {
    values.push_back(p->value);
    GetMatrix(in, ArchiveKey(prefix, p->name), values.back());
  }
  for (std::size_t k = 0; k < params.size(); ++k)
    params[k]->value = std::move(values[k]);
}

void PutAdam(ArchiveWriter& out, std::string_view prefix, const Adam<float>& adam) {
  out.PutInt(ArchiveKey(prefix, "step"), adam.step_count());
  for (std::size_t k = 0; k < adam.first_moments().size(); ++k) {
    PutMatrix(out, MomentKey(prefix, 'm', k), adam.first_moments()[k]);
    PutMatrix(out, MomentKey(prefix, 'v', k), adam.second_moments()[k]);
  }
}

void GetAdam(const ArchiveReader& in, std::string_view prefix, Adam<float>& adam) {
  const std::size_t n = adam.first_moments().size();
  std::vector<Matrix<float>> first(n);
  std::vector<Matrix<float>> second(n);
  for (std::size_t k = 0; k < n; ++k) {
    first[k] = adam.first_moments()[k];
    second[k] = adam.second_moments()[k];
    GetMatrix(in, MomentKey(prefix, 'm', k), first[k]);
    GetMatrix(in, MomentKey(prefix, 'v', k), second[k]);
  }
  adam.RestoreState(in.GetInt(ArchiveKey(prefix, "step")), first, second);
}

}  // namespace rlnav::nn
