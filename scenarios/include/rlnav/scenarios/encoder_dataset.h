// Encoder dataset files (scenarios/encoder_dataset.yaml, Section 4.4.1): the collision dataset
// `rlnav encoder dataset` draws (the rlnav::scenarios library, which links the encoder).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rlnav/encoder/collision_dataset.h"
#include "rlnav/scenarios/scenario.h"

namespace rlnav {

/// An encoder dataset file (scenarios/encoder_dataset.yaml, Section 4.4.1): the collision dataset
/// `rlnav encoder dataset` draws. Keys in docs/scenarios.md; loading is strict as for scenarios.
struct EncoderDatasetSpec {
  std::string name;         ///< defaults to the file's stem
  std::string description;  ///< free text, may be empty
  CollisionDatasetConfig dataset;
  std::uint64_t seed = 1;      ///< seed of GenerateCollisionDataset
  std::filesystem::path file;  ///< the file it was loaded from; informative only
};

/// Parses encoder dataset text (a map with `dataset:`; `name`, `description` and `seed` optional).
/// Throws InputError as ParseScenario, including the ranges of
/// rlnav::Validate(CollisionDatasetConfig).
EncoderDatasetSpec ParseEncoderDataset(std::string_view text, std::string file = "<string>");
/// Loads an encoder dataset file.
EncoderDatasetSpec LoadEncoderDataset(const std::filesystem::path& path);
/// YAML text of `spec` with every key; ParseEncoderDataset gives it back.
std::string EmitEncoderDataset(const EncoderDatasetSpec& spec);
/// Names (file stems) of the encoder dataset files in ScenarioDirectory(), sorted.
std::vector<std::string> BuiltinEncoderDatasetNames();
/// A path (as LoadScenarioByName) is loaded as a file, a name from ScenarioDirectory().
EncoderDatasetSpec LoadEncoderDatasetByName(std::string_view path_or_name);

}  // namespace rlnav
