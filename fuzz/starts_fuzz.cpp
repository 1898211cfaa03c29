// `rlnav eval --seeds` starts files: read as one-pose starts (navigation's world) and as leader +
// follower starts (follower_deploy's world). Either every start is finite and passes
// CheckStartPose, or the reader throws naming the file; nothing else.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "commands.h"
#include "fuzz_support.h"
#include "input_files.h"
#include "rlnav/scenarios/scenario.h"

namespace {

void Read(const std::filesystem::path& path, bool two_poses, const rlnav::Scenario& scenario) {
  const double follower_radius =
      two_poses ? std::get<rlnav::FollowerConfig>(scenario.config).follower.radius : 0.0;
  std::vector<rlnav::tools::StartPoses> starts;
  try {
    starts = rlnav::tools::ReadStarts(path, two_poses, scenario.world(), follower_radius);
  } catch (const rlnav::tools::UsageError& e) {
    rlnav::fuzz::CheckNamesFile(e, "starts.csv");
    return;
  }
  if (starts.empty()) rlnav::fuzz::ContractViolation("no starts and no error");
  for (const auto& s : starts) {
    if (s.size() != (two_poses ? 2u : 1u)) rlnav::fuzz::ContractViolation("a start of wrong size");
    // Accepted starts are held to the same check again; it must not throw.
    rlnav::CheckStartPose(scenario.world(), scenario.world().robots.front().radius, s[0]);
    if (two_poses) rlnav::CheckStartPose(scenario.world(), follower_radius, s[1]);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const rlnav::Scenario navigation = rlnav::BuiltinScenario("navigation");
  static const rlnav::Scenario follower = rlnav::BuiltinScenario("follower_deploy");
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto path = rlnav::fuzz::AsFile(bytes, "starts.csv");
  Read(path, false, navigation);
  Read(path, true, follower);
  return 0;
}
