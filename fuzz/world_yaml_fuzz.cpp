// WORLD.yaml (docs/world_yaml.md): ParseWorldYaml either returns a world that survives its own
// emitter unchanged, or throws std::invalid_argument naming the file; nothing else.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "rlnav/scenarios/world_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  rlnav::WorldConfig world;
  try {
    world = rlnav::ParseWorldYaml(text, "world.yaml");
  } catch (const std::invalid_argument& e) {
    rlnav::fuzz::CheckNamesFile(e, "world.yaml");
    return 0;
  }
  const std::string emitted = rlnav::EmitWorldYaml(world);
  const std::string again = rlnav::EmitWorldYaml(rlnav::ParseWorldYaml(emitted, "emitted.yaml"));
  if (again != emitted) {
    rlnav::fuzz::ContractViolation("EmitWorldYaml(ParseWorldYaml(EmitWorldYaml(w))) differs:\n" +
                                   emitted + "\n---\n" + again);
  }
  return 0;
}
