#include "rlnav/render/image.h"

#include <stdexcept>
#include <string>
#include <string_view>

#include "files.h"
#include "rlnav/io/file_io.h"

namespace rlnav::render {

Color Image::At(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height) {
    throw std::out_of_range("Image::At: pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") outside " + std::to_string(width) + "x" + std::to_string(height));
  }
  const std::size_t i = (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

namespace internal {

void RequireWritableTarget(const std::filesystem::path& path) {
  if (path.empty() || !path.has_filename()) {
    throw std::invalid_argument("output path '" + path.string() + "' names no file");
  }
  const std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
  if (!std::filesystem::is_directory(dir)) {
    throw std::invalid_argument("output directory '" + dir.string() + "' does not exist");
  }
}

}  // namespace internal

void WritePng(const Image& image, const std::filesystem::path& path) {
  internal::RequireWritableTarget(path);
  const std::vector<std::uint8_t> bytes = EncodePng(image);
  WriteFileAtomically(path,
                      std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace rlnav::render
