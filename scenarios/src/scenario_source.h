// Where the keys of a loaded scenario are: the parsed documents of its `base:` chain, kept with the
// Scenario so that errors found after loading (by Build) are reported at the key's file and line.
#pragma once

#include <stdexcept>
#include <vector>

#include "rlnav/scenarios/scenario.h"
#include "rlnav/scenarios/yaml_node.h"

namespace rlnav {

namespace internal {

/// One file of a `base:` chain.
struct Layer {
  YamlDocument document;
  YamlNode root;
};

/// Rethrows a validator's error "<path>: <detail>" as an InputError in the layer whose value it
/// concerns: the topmost layer that set the value (or replaced a list or scalar on its path), else
/// the one holding most of the path. `layers`: base-most first, not empty.
[[noreturn]] void RethrowInLayers(const std::invalid_argument& error,
                                  const std::vector<Layer>& layers);

}  // namespace internal

struct ScenarioSource {
  std::vector<internal::Layer> layers;  ///< base-most first
};

}  // namespace rlnav
