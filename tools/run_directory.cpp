#include "run_directory.h"

#include "commands.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/input_error.h"
#include "rlnav/io/text.h"

namespace rlnav::tools {

std::filesystem::path PrepareOutputFile(const std::filesystem::path& path) {
  const std::filesystem::path target = ResolveOutputPath(path);
  const std::filesystem::path dir = target.parent_path();
  RemoveStaleTemporaries(dir.empty() ? std::filesystem::path(".") : dir);
  return target;
}

void CheckDistinctFiles(const std::vector<NamedFile>& inputs,
                        const std::vector<NamedFile>& outputs) {
  try {
    RequireDistinctFiles(inputs, outputs);
  } catch (const InputError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace rlnav::tools
