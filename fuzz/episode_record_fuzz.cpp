// Episode records (docs/records.md: a directory of episode.csv, robots.csv and obstacles.csv).
// The input is the three files in that order, separated by lines "%%" (a file without its section
// is missing). ReadEpisodeRecord either returns a record that WriteEpisodeRecord writes back to
// files that read and write again byte for byte, or throws std::invalid_argument naming one of the
// files; nothing else.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "rlnav/eval/episode_record.h"
#include "rlnav/io/file_io.h"

namespace {

constexpr std::string_view kFiles[] = {rlnav::kEpisodeCsv, rlnav::kRobotsCsv, rlnav::kObstaclesCsv};

std::string Contents(const std::filesystem::path& dir) {
  std::string all;
  for (const std::string_view name : kFiles) {
    all += rlnav::ReadTextFile(dir / name);
    all += "\n%%\n";
  }
  return all;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::filesystem::path dir = rlnav::fuzz::ScratchDirectory() / "record";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto sections = rlnav::fuzz::SplitSections(bytes, 3);
  for (std::size_t i = 0; i < sections.size(); ++i) {
    rlnav::fuzz::WriteBytes(dir / kFiles[i], sections[i]);
  }
  rlnav::EpisodeRecord record;
  try {
    record = rlnav::ReadEpisodeRecord(dir);
  } catch (const std::invalid_argument& e) {
    rlnav::fuzz::CheckNamesFile(e, ".csv");
    return 0;
  }
  const std::filesystem::path once = rlnav::fuzz::ScratchDirectory() / "written";
  const std::filesystem::path twice = rlnav::fuzz::ScratchDirectory() / "rewritten";
  std::filesystem::remove_all(once);
  std::filesystem::remove_all(twice);
  rlnav::WriteEpisodeRecord(record, once);
  rlnav::WriteEpisodeRecord(rlnav::ReadEpisodeRecord(once), twice);
  if (Contents(once) != Contents(twice)) {
    rlnav::fuzz::ContractViolation("a record read back from its own files writes other files");
  }
  return 0;
}
