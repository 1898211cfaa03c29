// The .rlnn parameter file and the optimiser state file (docs/nn.md), and the entries of networks
// and optimisers in io's named-entry archive (policy and checkpoint files). Both file formats are
// built from io's binary plumbing (rlnav/io/binary.h: little-endian fields, CRC-32 trailer) and
// written with io's atomic writer.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "rlnav/io/archive.h"
#include "rlnav/nn/optimizer.h"
#include "rlnav/nn/sequential.h"

namespace rlnav::nn {

/// A parameter file could not be written, or read back as what it claims to be. The message names
/// the file and the problem (truncated, checksum mismatch, bad magic, version, shape, ...).
class SerializationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Current version of the parameter file format (docs/nn.md, "Parameter file format").
inline constexpr std::uint32_t kParameterFileVersion = 1;

/// Writes names, shapes and values of `params` to `path` atomically: the bytes go to a temporary
/// file in the same directory, which is fsync'ed and renamed over `path`, so a reader sees the old
/// file or the new one, never a partial one. Throws SerializationError on any I/O failure.
template <typename T>
void SaveParameters(std::span<const Parameter<T>* const> params, const std::filesystem::path& path);

/// Reads `path` into `params`. The file must be version kParameterFileVersion, hold the same scalar
/// type T, pass its CRC-32 and list the same parameter names and shapes in the same order;
/// otherwise throws SerializationError and leaves `params` unchanged.
template <typename T>
void LoadParameters(std::span<Parameter<T>* const> params, const std::filesystem::path& path);

/// SaveParameters(net.parameters(), path).
template <typename T>
void Save(const Sequential<T>& net, const std::filesystem::path& path) {
  SaveParameters<T>(net.parameters(), path);
}

/// LoadParameters(net.parameters(), path).
template <typename T>
void Load(Sequential<T>& net, const std::filesystem::path& path) {
  LoadParameters<T>(net.parameters(), path);
}

extern template void SaveParameters<float>(std::span<const Parameter<float>* const>,
                                           const std::filesystem::path&);
extern template void SaveParameters<double>(std::span<const Parameter<double>* const>,
                                            const std::filesystem::path&);
extern template void LoadParameters<float>(std::span<Parameter<float>* const>,
                                           const std::filesystem::path&);
extern template void LoadParameters<double>(std::span<Parameter<double>* const>,
                                            const std::filesystem::path&);

/// Current version of the optimiser state file format (docs/nn.md, "Optimiser state file").
inline constexpr std::uint32_t kOptimizerFileVersion = 1;

/// Writes the state of `adam` (step count, and for every parameter its name, shape and the two
/// moment matrices) to `path` atomically with a CRC-32, like SaveParameters. The parameter values
/// are not included: save them with SaveParameters. Throws SerializationError on I/O failure.
template <typename T>
void SaveAdamState(const Adam<T>& adam, std::span<const Parameter<T>* const> params,
                   const std::filesystem::path& path);

/// Restores `adam` from a file written by SaveAdamState for the same parameter list (names and
/// shapes checked in order, scalar type, version, CRC-32). Throws SerializationError, leaving
/// `adam` unchanged, on any mismatch or corruption.
template <typename T>
void LoadAdamState(Adam<T>& adam, std::span<const Parameter<T>* const> params,
                   const std::filesystem::path& path);

extern template void SaveAdamState<float>(const Adam<float>&,
                                          std::span<const Parameter<float>* const>,
                                          const std::filesystem::path&);
extern template void SaveAdamState<double>(const Adam<double>&,
                                           std::span<const Parameter<double>* const>,
                                           const std::filesystem::path&);
extern template void LoadAdamState<float>(Adam<float>&, std::span<const Parameter<float>* const>,
                                          const std::filesystem::path&);
extern template void LoadAdamState<double>(Adam<double>&, std::span<const Parameter<double>* const>,
                                           const std::filesystem::path&);

// --- entries of io's named-entry archive (rlnav/io/archive.h) ---

/// Entry `key`: u64 rows, u64 cols, then the values column-major as float32 bit patterns.
void PutMatrix(ArchiveWriter& out, std::string_view key, const Matrix<float>& m);
/// Reads a PutMatrix entry; if `m` is non-empty its shape must match, otherwise it is resized.
/// Throws ArchiveError naming the file and the key.
void GetMatrix(const ArchiveReader& in, std::string_view key, Matrix<float>& m);
/// Every parameter value under "<prefix>/<name>" (PutMatrix).
void PutParameters(ArchiveWriter& out, std::string_view prefix,
                   std::span<const Parameter<float>* const> params);
/// Reads every parameter PutParameters wrote (names and shapes must match); on failure throws
/// ArchiveError and leaves `params` unchanged.
void GetParameters(const ArchiveReader& in, std::string_view prefix,
                   std::span<Parameter<float>* const> params);
/// Step count and moments of `adam` under "<prefix>/step" (int), "<prefix>/m<k>" and
/// "<prefix>/v<k>" (PutMatrix).
void PutAdam(ArchiveWriter& out, std::string_view prefix, const Adam<float>& adam);
/// Restores what PutAdam wrote (shapes must match); throws ArchiveError.
void GetAdam(const ArchiveReader& in, std::string_view prefix, Adam<float>& adam);

}  // namespace rlnav::nn
