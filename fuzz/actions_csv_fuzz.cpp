// ACTIONS.csv of `rlnav rollout` (docs/world_yaml.md), read against the two-robot world
// scenarios/worlds/box_patrol.yaml: either a table of N steps x 2 robots of finite actions, or an
// std::invalid_argument naming the file; nothing else (the -1 first step of issue 14 segfaulted).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "input_files.h"
#include "rlnav/scenarios/world_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const rlnav::WorldConfig world =
      rlnav::LoadWorldYaml(RLNAV_SOURCE_DIR "/scenarios/worlds/box_patrol.yaml");
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto path = rlnav::fuzz::AsFile(bytes, "actions.csv");
  rlnav::tools::ActionTable table;
  try {
    table = rlnav::tools::ReadActions(path, world);
  } catch (const std::invalid_argument& e) {
    rlnav::fuzz::CheckNamesFile(e, "actions.csv");
    return 0;
  }
  if (table.num_steps < 0 ||
      table.actions.size() != static_cast<std::size_t>(table.num_steps) * world.robots.size()) {
    rlnav::fuzz::ContractViolation("the table's size is not steps x robots");
  }
  for (const auto& a : table.actions) {
    if (!std::isfinite(a[0]) || !std::isfinite(a[1])) {
      rlnav::fuzz::ContractViolation("a non-finite action was accepted");
    }
  }
  return 0;
}
