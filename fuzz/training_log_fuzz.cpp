// Training logs (train_log.csv, read by `rlnav plot training`): ReadTrainingLogCsv either returns
// the rows, or throws std::invalid_argument naming the file; nothing else.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string_view>

#include "fuzz_support.h"
#include "rlnav/render/training_log.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto path = rlnav::fuzz::AsFile(bytes, "train_log.csv");
  try {
    const rlnav::render::TrainingLog log =
        rlnav::render::ReadTrainingLogCsv(path, std::numeric_limits<double>::quiet_NaN(), "fuzz");
    if (log.episodes.empty()) rlnav::fuzz::ContractViolation("a log without rows was accepted");
  } catch (const std::invalid_argument& e) {
    rlnav::fuzz::CheckNamesFile(e, "train_log.csv");
  }
  return 0;
}
