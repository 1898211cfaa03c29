// What the YAML archives (config_yaml.h) and the emitters of scenarios and encoder datasets share
// with the WORLD.yaml binding: the text of a number.
#pragma once

#include <string>

namespace rlnav::internal {

/// Shortest decimal text that parses back to the same double; .inf, -.inf, .nan otherwise.
std::string FormatNumber(double value);

}  // namespace rlnav::internal
