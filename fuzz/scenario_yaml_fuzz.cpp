// Scenario YAML (docs/scenarios.md): ParseScenario either returns a scenario that survives its
// own emitter unchanged, or throws std::invalid_argument naming the file; nothing else.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "rlnav/scenarios/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // Relative `base:` and model paths resolve against the scratch directory, where nothing is.
  const std::string file = (rlnav::fuzz::ScratchDirectory() / "fuzz.yaml").string();
  rlnav::Scenario scenario;
  try {
    scenario = rlnav::ParseScenario(text, file);
  } catch (const std::invalid_argument& e) {
    // An error in a `base:` file names that file, which is named in this one.
    rlnav::fuzz::CheckNamesFile(e, ".yaml");
    return 0;
  }
  const std::string emitted = rlnav::EmitScenario(scenario);
  const std::string again = rlnav::EmitScenario(rlnav::ParseScenario(emitted, file));
  if (again != emitted) {
    rlnav::fuzz::ContractViolation("EmitScenario(ParseScenario(EmitScenario(s))) differs:\n" +
                                   emitted + "\n---\n" + again);
  }
  return 0;
}
