// Where the package's data is found (the built-in scenarios, the shipped models), the built-in
// scenarios by name, and a model path as a scenario names it.
#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "rlnav/io/text.h"
#include "rlnav/scenarios/scenario.h"
#include "rlnav/scenarios/yaml_node.h"
#include "scenario_internal.h"

namespace rlnav {

// --- where the package's data is found ---

namespace {

// The file of the binary this code is part of: librlnav_scenarios.so when built shared; as a
// static library, the executable or shared object it was linked into (the `rlnav` program, a
// user's program, the Python extension). Empty if the system does not say.
std::filesystem::path ThisBinary() {
  static const char anchor = 0;
  Dl_info info;
  link_map* map = nullptr;
  std::error_code ec;
  if (dladdr1(&anchor, &info, reinterpret_cast<void**>(&map), RTLD_DL_LINKMAP) != 0 &&
      map != nullptr && map->l_name != nullptr && map->l_name[0] != '\0') {
    return std::filesystem::weakly_canonical(map->l_name, ec);
  }
  // The main program has no name in its link map (dladdr gives argv[0], perhaps a bare name).
  return std::filesystem::canonical("/proc/self/exe", ec);
}

// True if `file` is `dir` or inside it (both absolute and normal).
bool IsWithin(const std::filesystem::path& file, const std::filesystem::path& dir) {
  const std::filesystem::path relative = file.lexically_relative(dir);
  return !relative.empty() && *relative.begin() != "..";
}

// A data directory of the package (`name`: scenarios or models) and every place looked for it.
struct DataDirectory {
  std::filesystem::path path;  // the first place that is a directory, else the first place
  bool found = false;          // whether `path` is a directory
  std::string looked_in;       // "'<place>' (<why>), ...", for error messages
};

// The one lookup of ScenarioDirectory() and ModelDirectory(), in this order: $`variable` if set
// (and then nothing else); share/rlnav/<name> relative to ThisBinary() as installed (from bin/ or
// lib/), so an install moved to another prefix still finds its data; for a binary inside the
// build tree, the source tree's <name>/; last the configured prefix's share/rlnav/<name>, for a
// user's program linking the static library from there.
DataDirectory FindDataDirectory(const char* variable, const char* name) {
  std::vector<std::pair<std::filesystem::path, std::string>> places;
  std::string looked_in;
  if (const char* dir = std::getenv(variable); dir != nullptr && *dir != '\0') {
    places.emplace_back(dir, std::string("$") + variable);
  } else {
    looked_in = std::string("$") + variable + " (not set), ";
    static const std::filesystem::path binary = ThisBinary();
    if (!binary.empty()) {
      for (const char* to_data : {RLNAV_BINDIR_TO_DATADIR, RLNAV_LIBDIR_TO_DATADIR}) {
        const std::filesystem::path place =
            (binary.parent_path() / to_data / "rlnav" / name).lexically_normal();
        if (places.empty() || places.back().first != place) {
          places.emplace_back(place, "installed beside " + Quote(binary.string()));
        }
      }
      static const std::filesystem::path build_tree = [] {
        std::error_code ec;
        return std::filesystem::weakly_canonical(RLNAV_BUILD_DIR, ec);
      }();
      if (IsWithin(binary, build_tree)) {
        places.emplace_back(std::filesystem::path(RLNAV_SOURCE_DIR) / name,
                            "the source tree, for a binary in the build tree");
      }
    }
    // Empty in a wheel build, whose data the package points the variables at (rlnav/_data.py).
    if (const std::string_view prefix = RLNAV_INSTALL_DATADIR; !prefix.empty()) {
      places.emplace_back(std::filesystem::path(prefix) / "rlnav" / name,
                          "the configured install prefix");
    }
  }
  DataDirectory result;
  result.path = places.front().first;
  for (std::size_t i = 0; i < places.size(); ++i) {
    if (i > 0) looked_in += ", ";
    looked_in += Quote(places[i].first.string()) + " (" + places[i].second + ")";
    std::error_code ec;
    if (!result.found && std::filesystem::is_directory(places[i].first, ec)) {
      result.path = places[i].first;
      result.found = true;
    }
  }
  result.looked_in = std::move(looked_in);
  return result;
}

DataDirectory FindScenarioDirectory() {
  return FindDataDirectory("RLNAV_SCENARIO_DIR", "scenarios");
}

DataDirectory FindModelDirectory() {
  return FindDataDirectory("RLNAV_MODEL_DIR", "models");
}

}  // namespace

// --- built-in scenarios ---

std::filesystem::path ScenarioDirectory() {
  return FindScenarioDirectory().path;
}

std::vector<std::string> BuiltinScenarioNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(ScenarioDirectory(), ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml" &&
        !IsEncoderDatasetFile(entry.path())) {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::filesystem::path ModelDirectory() {
  return FindModelDirectory().path;
}

std::filesystem::path ResolveModelPath(const std::string& model,
                                       const std::filesystem::path& scenario_dir,
                                       std::string_view base_what) {
  const std::filesystem::path path(model);
  std::error_code ec;
  if (path.is_absolute()) {
    if (std::filesystem::is_regular_file(path, ec)) return path.lexically_normal();
    throw std::invalid_argument(
        "no model file " + Quote(model) + ": " +
        (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file"));
  }
  const std::filesystem::path base = scenario_dir.empty() ? "." : scenario_dir;
  const std::filesystem::path local = (base / path).lexically_normal();
  if (std::filesystem::is_regular_file(local, ec)) return local;
  const bool bare = model.find('/') == std::string::npos;
  const DataDirectory models = FindModelDirectory();
  const std::filesystem::path shipped = (models.path / path).lexically_normal();
  if (bare && std::filesystem::is_regular_file(shipped, ec)) return shipped;
  std::string message = "no model file " + Quote(model) + ": looked for " + Quote(local.string());
  message += " (relative to ";
  message += base_what;
  message += ")";
  if (bare && models.found) {
    message += " and " + Quote(shipped.string()) + " (the shipped models)";
  } else if (bare) {
    message +=
        " and among the shipped models, whose directory was looked for in " + models.looked_in;
  } else {
    message += "; a path with a directory is not looked up among the shipped models";
  }
  throw std::invalid_argument(message);
}

agents::TrainerConfig TrainerConfigFor(const Scenario& scenario, std::string_view algorithm) {
  const agents::TrainerConfig defaults = agents::DefaultTrainerConfig(algorithm);
  agents::TrainerConfig config = scenario.training.trainer;
  config.stop_score = defaults.stop_score;
  if (scenario.kind() == EnvKind::kLeader) config.stop_score = 1600.0;    // SPEC §7
  if (scenario.kind() == EnvKind::kFollower) config.stop_score = 4200.0;  // SPEC §7
  if (scenario.training.stop_score) config.stop_score = *scenario.training.stop_score;
  config.average_window = scenario.training.average_window.value_or(defaults.average_window);
  return config;
}

std::filesystem::path ScenarioPath(std::string_view name) {
  const std::filesystem::path path = ScenarioDirectory() / (std::string(name) + ".yaml");
  std::error_code ec;
  if (!name.empty() && name.find('/') == std::string_view::npos &&
      std::filesystem::is_regular_file(path, ec)) {
    return path;
  }
  std::string message = "unknown scenario '";
  message += name;
  const DataDirectory scenarios = FindScenarioDirectory();
  if (!scenarios.found) {
    message += "' (no built-in scenarios: looked for their directory in ";
    message += scenarios.looked_in;
    message += "; give the path of a .yaml file, or set RLNAV_SCENARIO_DIR)";
    throw std::invalid_argument(message);
  }
  message += "' (built-in: ";
  const std::vector<std::string> names = BuiltinScenarioNames();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) message += ", ";
    message += names[i];
  }
  message += "; or give the path of a .yaml file)";
  throw std::invalid_argument(message);
}

Scenario BuiltinScenario(std::string_view name) {
  return LoadScenario(ScenarioPath(name));
}

Scenario LoadScenarioByName(std::string_view path_or_name) {
  if (internal::NamesAFile(path_or_name)) {
    return LoadScenario(std::filesystem::path(path_or_name));
  }
  return BuiltinScenario(path_or_name);
}

bool IsEncoderDatasetFile(const std::filesystem::path& path) {
  try {
    const YamlDocument document = YamlDocument::Load(path);
    return document.root().IsMap() && document.root().Has("dataset");
  } catch (const std::exception&) {
    return false;  // unreadable or malformed: a scenario, whose loader reports the problem
  }
}

}  // namespace rlnav
