#include "rlnav/nn/serialization.h"

#include <array>
#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "check.h"
#include "rlnav/io/file_io.h"

namespace rlnav::nn {
namespace {

// Layout (docs/nn.md): 32-byte header, one record per parameter, CRC-32 trailer. Little-endian.
constexpr std::array<unsigned char, 8> kMagic = {'R', 'L', 'N', 'A', 'V', 'N', 'N', '\0'};
constexpr std::size_t kHeaderBytes = 32;
constexpr std::size_t kTrailerBytes = 4;

template <typename T>
constexpr const char* ScalarName() {
  return sizeof(T) == 4 ? "float32" : "float64";
}

std::string ScalarNameFromCode(std::uint32_t code) {
  if (code == 4) return "float32";
  if (code == 8) return "float64";
  return "unknown scalar code " + std::to_string(code);
}

template <typename U>
void PutLe(std::vector<unsigned char>& out, U value) {
  for (std::size_t k = 0; k < sizeof(U); ++k) {
    out.push_back(static_cast<unsigned char>(value >> (8 * k)));
  }
}

template <typename U>
U GetLe(const unsigned char* p) {
  U value = 0;
  for (std::size_t k = 0; k < sizeof(U); ++k)
    value |= static_cast<U>(p[k]) << (8 * k);
  return value;
}

template <typename T>
using Bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;

std::string Hex(std::uint32_t v) {
  std::ostringstream out;
  out << "0x" << std::hex << v;
  return out.str();
}

[[noreturn]] void Fail(const char* op, const std::filesystem::path& path, const std::string& what) {
  throw SerializationError(std::string(op) + "('" + path.string() + "'): " + what);
}

std::string Errno() {
  return std::strerror(errno);
}

// io's atomic writer (temporary beside the target, every write checked, fsync, rename); its
// I/O errors become SerializationErrors, a refused target (a FIFO, a device) stays an InputError.
void WriteAtomically(const std::filesystem::path& path, const std::vector<unsigned char>& bytes) {
  try {
    WriteFileAtomically(
        path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  } catch (const std::system_error& e) {
    Fail("SaveParameters", path, e.what());
  }
}

}  // namespace

namespace internal {

std::uint32_t Crc32(std::span<const unsigned char> bytes, std::uint32_t crc) {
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
  for (unsigned char b : bytes)
    crc = table[(crc ^ b) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

}  // namespace internal

template <typename T>
void SaveParameters(std::span<const Parameter<T>* const> params,
                    const std::filesystem::path& path) {
  std::vector<unsigned char> out;
  out.insert(out.end(), kMagic.begin(), kMagic.end());
  PutLe<std::uint32_t>(out, kParameterFileVersion);
  PutLe<std::uint32_t>(out, sizeof(T));
  PutLe<std::uint64_t>(out, 0);  // file size, patched below
  PutLe<std::uint32_t>(out, static_cast<std::uint32_t>(params.size()));
  PutLe<std::uint32_t>(out, 0);  // reserved
  RLNAV_NN_ASSERT(out.size() == kHeaderBytes);
  for (const Parameter<T>* p : params) {
    PutLe<std::uint32_t>(out, static_cast<std::uint32_t>(p->name.size()));
    out.insert(out.end(), p->name.begin(), p->name.end());
    PutLe<std::uint64_t>(out, static_cast<std::uint64_t>(p->value.rows()));
    PutLe<std::uint64_t>(out, static_cast<std::uint64_t>(p->value.cols()));
    const T* data = p->value.data();
    for (Index k = 0; k < p->value.size(); ++k)
      PutLe(out, std::bit_cast<Bits<T>>(data[k]));
  }
  const std::uint64_t size = out.size() + kTrailerBytes;
  for (std::size_t k = 0; k < 8; ++k)
    out[16 + k] = static_cast<unsigned char>(size >> (8 * k));
  PutLe<std::uint32_t>(out, internal::Crc32(out));
  WriteAtomically(path, out);
}

template <typename T>
void LoadParameters(std::span<Parameter<T>* const> params, const std::filesystem::path& path) {
  constexpr const char* kOp = "LoadParameters";
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(kOp, path, "cannot open file: " + Errno());
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
  if (in.bad()) Fail(kOp, path, "read error");
  const std::size_t size = bytes.size();
  if (size < kHeaderBytes + kTrailerBytes) {
    Fail(kOp, path,
         "truncated: file has " + std::to_string(size) + " bytes, less than the " +
             std::to_string(kHeaderBytes + kTrailerBytes) + "-byte header and checksum");
  }
  if (!std::equal(kMagic.begin(), kMagic.end(), bytes.begin())) {
    Fail(kOp, path, "bad magic: not an rlnav parameter file");
  }
  const unsigned char* p = bytes.data();
  const auto version = GetLe<std::uint32_t>(p + 8);
  if (version != kParameterFileVersion) {
    Fail(kOp, path,
         "unsupported format version " + std::to_string(version) + " (this build reads version " +
             std::to_string(kParameterFileVersion) + ")");
  }
  const auto declared = GetLe<std::uint64_t>(p + 16);
  if (declared != size) {
    Fail(kOp, path,
         (size < declared ? "truncated: header declares " : "size mismatch: header declares ") +
             std::to_string(declared) + " bytes, file has " + std::to_string(size));
  }
  const auto stored_crc = GetLe<std::uint32_t>(p + size - kTrailerBytes);
  const std::uint32_t crc = internal::Crc32({p, size - kTrailerBytes});
  if (crc != stored_crc) {
    Fail(kOp, path,
         "checksum mismatch: stored " + Hex(stored_crc) + ", computed " + Hex(crc) +
             " (file is corrupted)");
  }
  const auto scalar = GetLe<std::uint32_t>(p + 12);
  if (scalar != sizeof(T)) {
    Fail(kOp, path,
         "scalar type mismatch: file holds " + ScalarNameFromCode(scalar) + ", network uses " +
             ScalarName<T>());
  }
  const auto count = GetLe<std::uint32_t>(p + 24);
  if (count != params.size()) {
    Fail(kOp, path,
         "parameter count mismatch: file has " + std::to_string(count) + ", network has " +
             std::to_string(params.size()));
  }

  // Decode everything before touching the network, so a failed load leaves it unchanged.
  const std::size_t end = size - kTrailerBytes;
  std::size_t pos = kHeaderBytes;
  auto need = [&](std::size_t n, std::size_t k, const char* what) {
    if (n > end - pos) {
      Fail(kOp, path,
           "corrupt: " + std::string(what) + " of parameter " + std::to_string(k) +
               " extends past the end of the data");
    }
  };
  std::vector<Matrix<T>> values(params.size());
  for (std::size_t k = 0; k < params.size(); ++k) {
    const Parameter<T>& target = *params[k];
    need(4, k, "name length");
    const auto name_size = GetLe<std::uint32_t>(p + pos);
    pos += 4;
    need(name_size, k, "name");
    const std::string name(reinterpret_cast<const char*>(p + pos), name_size);
    pos += name_size;
    if (name != target.name) {
      Fail(kOp, path,
           "parameter " + std::to_string(k) + " name mismatch: file has '" + name +
               "', network has '" + target.name + "'");
    }
    need(16, k, "shape");
    const auto rows = GetLe<std::uint64_t>(p + pos);
    const auto cols = GetLe<std::uint64_t>(p + pos + 8);
    pos += 16;
    if (rows != static_cast<std::uint64_t>(target.value.rows()) ||
        cols != static_cast<std::uint64_t>(target.value.cols())) {
      Fail(kOp, path,
           "shape mismatch for parameter " + std::to_string(k) + " '" + name + "': file has (" +
               std::to_string(rows) + " x " + std::to_string(cols) + "), network has " +
               internal::ShapeString(target.value.rows(), target.value.cols()));
    }
    const std::size_t n = static_cast<std::size_t>(target.value.size());
    need(n * sizeof(T), k, "values");
    values[k].resize(target.value.rows(), target.value.cols());
    T* data = values[k].data();
    for (std::size_t e = 0; e < n; ++e) {
      data[e] = std::bit_cast<T>(GetLe<Bits<T>>(p + pos));
      pos += sizeof(T);
    }
  }
  if (pos != end) {
    Fail(kOp, path,
         "corrupt: " + std::to_string(end - pos) + " unexpected bytes after the last parameter");
  }
  for (std::size_t k = 0; k < params.size(); ++k)
    params[k]->value = std::move(values[k]);
}

namespace {
// Optimiser state layout (docs/nn.md): the 32-byte header of a parameter file with its own magic,
// the step count (u64), then per parameter: name, rows, cols, m values, v values; CRC-32 trailer.
constexpr std::array<unsigned char, 8> kOptimizerMagic = {'R', 'L', 'N', 'A', 'V', 'O', 'P', 'T'};
}  // namespace

template <typename T>
void SaveAdamState(const Adam<T>& adam, std::span<const Parameter<T>* const> params,
                   const std::filesystem::path& path) {
  if (adam.first_moments().size() != params.size()) {
    Fail("SaveAdamState", path,
         "optimiser has " + std::to_string(adam.first_moments().size()) +
             " moment matrices, parameter list has " + std::to_string(params.size()));
  }
  std::vector<unsigned char> out;
  out.insert(out.end(), kOptimizerMagic.begin(), kOptimizerMagic.end());
  PutLe<std::uint32_t>(out, kOptimizerFileVersion);
  PutLe<std::uint32_t>(out, sizeof(T));
  PutLe<std::uint64_t>(out, 0);  // file size, patched below
  PutLe<std::uint32_t>(out, static_cast<std::uint32_t>(params.size()));
  PutLe<std::uint32_t>(out, 0);  // reserved
  PutLe<std::uint64_t>(out, static_cast<std::uint64_t>(adam.step_count()));
  for (std::size_t k = 0; k < params.size(); ++k) {
    const Parameter<T>* p = params[k];
    PutLe<std::uint32_t>(out, static_cast<std::uint32_t>(p->name.size()));
    out.insert(out.end(), p->name.begin(), p->name.end());
    PutLe<std::uint64_t>(out, static_cast<std::uint64_t>(p->value.rows()));
    PutLe<std::uint64_t>(out, static_cast<std::uint64_t>(p->value.cols()));
    for (const Matrix<T>* moment : {&adam.first_moments()[k], &adam.second_moments()[k]}) {
      RLNAV_NN_ASSERT(moment->rows() == p->value.rows() && moment->cols() == p->value.cols());
      for (Index e = 0; e < moment->size(); ++e)
        PutLe(out, std::bit_cast<Bits<T>>(moment->data()[e]));
    }
  }
  const std::uint64_t size = out.size() + kTrailerBytes;
  for (std::size_t k = 0; k < 8; ++k)
    out[16 + k] = static_cast<unsigned char>(size >> (8 * k));
  PutLe<std::uint32_t>(out, internal::Crc32(out));
  WriteAtomically(path, out);
}

template <typename T>
void LoadAdamState(Adam<T>& adam, std::span<const Parameter<T>* const> params,
                   const std::filesystem::path& path) {
  constexpr const char* kOp = "LoadAdamState";
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(kOp, path, "cannot open file: " + Errno());
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
  if (in.bad()) Fail(kOp, path, "read error");
  const std::size_t size = bytes.size();
  if (size < kHeaderBytes + 8 + kTrailerBytes) {
    Fail(kOp, path, "truncated: file has " + std::to_string(size) + " bytes");
  }
  if (!std::equal(kOptimizerMagic.begin(), kOptimizerMagic.end(), bytes.begin())) {
    Fail(kOp, path, "bad magic: not an rlnav optimiser state file");
  }
  const unsigned char* p = bytes.data();
  const auto version = GetLe<std::uint32_t>(p + 8);
  if (version != kOptimizerFileVersion) {
    Fail(kOp, path, "unsupported format version " + std::to_string(version));
  }
  const auto declared = GetLe<std::uint64_t>(p + 16);
  if (declared != size) {
    Fail(kOp, path,
         "size mismatch: header declares " + std::to_string(declared) + " bytes, file has " +
             std::to_string(size));
  }
  const auto stored_crc = GetLe<std::uint32_t>(p + size - kTrailerBytes);
  const std::uint32_t crc = internal::Crc32({p, size - kTrailerBytes});
  if (crc != stored_crc) {
    Fail(kOp, path,
         "checksum mismatch: stored " + Hex(stored_crc) + ", computed " + Hex(crc) +
             " (file is corrupted)");
  }
  const auto scalar = GetLe<std::uint32_t>(p + 12);
  if (scalar != sizeof(T)) {
    Fail(kOp, path,
         "scalar type mismatch: file holds " + ScalarNameFromCode(scalar) + ", optimiser uses " +
             ScalarName<T>());
  }
  const auto count = GetLe<std::uint32_t>(p + 24);
  if (count != params.size()) {
    Fail(kOp, path,
         "parameter count mismatch: file has " + std::to_string(count) + ", optimiser has " +
             std::to_string(params.size()));
  }
  const std::size_t end = size - kTrailerBytes;
  std::size_t pos = kHeaderBytes;
  const auto step = GetLe<std::uint64_t>(p + pos);
  pos += 8;
  auto need = [&](std::size_t n, std::size_t k) {
    if (n > end - pos) {
      Fail(kOp, path,
           "corrupt: record of parameter " + std::to_string(k) + " extends past the end");
    }
  };
  std::vector<Matrix<T>> first(params.size());
  std::vector<Matrix<T>> second(params.size());
  for (std::size_t k = 0; k < params.size(); ++k) {
    const Parameter<T>& target = *params[k];
    need(4, k);
    const auto name_size = GetLe<std::uint32_t>(p + pos);
    pos += 4;
    need(name_size, k);
    const std::string name(reinterpret_cast<const char*>(p + pos), name_size);
    pos += name_size;
    if (name != target.name) {
      Fail(kOp, path,
           "parameter " + std::to_string(k) + " name mismatch: file has '" + name +
               "', optimiser has '" + target.name + "'");
    }
    need(16, k);
    const auto rows = GetLe<std::uint64_t>(p + pos);
    const auto cols = GetLe<std::uint64_t>(p + pos + 8);
    pos += 16;
    if (rows != static_cast<std::uint64_t>(target.value.rows()) ||
        cols != static_cast<std::uint64_t>(target.value.cols())) {
      Fail(kOp, path, "shape mismatch for parameter '" + name + "'");
    }
    const std::size_t n = static_cast<std::size_t>(target.value.size());
    need(2 * n * sizeof(T), k);
    for (Matrix<T>* moment : {&first[k], &second[k]}) {
      moment->resize(target.value.rows(), target.value.cols());
      for (std::size_t e = 0; e < n; ++e) {
        moment->data()[e] = std::bit_cast<T>(GetLe<Bits<T>>(p + pos));
        pos += sizeof(T);
      }
    }
  }
  if (pos != end) Fail(kOp, path, "corrupt: unexpected bytes after the last parameter");
  try {
    adam.RestoreState(static_cast<std::int64_t>(step), first, second);
  } catch (const std::invalid_argument& e) {
    Fail(kOp, path, e.what());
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

}  // namespace rlnav::nn
