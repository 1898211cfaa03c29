#include "rlnav/render/image.h"

#include <stdexcept>
#include <string>
#include <string_view>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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

std::vector<std::uint8_t> EncodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != std::size_t(image.width) * std::size_t(image.height) * 3) {
    throw std::invalid_argument("EncodePng: image is empty or its rgb size (" +
                                std::to_string(image.rgb.size()) + ") is not width*height*3");
  }
  const cv::Mat rgb(image.height, image.width, CV_8UC3,
                    const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> bytes;
  // Fixed compression parameters so the bytes depend on the pixels only.
  const std::vector<int> params{cv::IMWRITE_PNG_COMPRESSION, 6, cv::IMWRITE_PNG_STRATEGY,
                                cv::IMWRITE_PNG_STRATEGY_DEFAULT};
  if (!cv::imencode(".png", bgr, bytes, params)) throw std::runtime_error("PNG encoding failed");
  return bytes;
}

void WritePng(const Image& image, const std::filesystem::path& path) {
  internal::RequireWritableTarget(path);
  const std::vector<std::uint8_t> bytes = EncodePng(image);
  WriteFileAtomically(path,
                      std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

Image ReadImage(const std::filesystem::path& path) {
  const cv::Mat bgr = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (bgr.empty()) throw std::invalid_argument("cannot read image '" + path.string() + "'");
  Image img;
  img.width = bgr.cols;
  img.height = bgr.rows;
  img.rgb.resize(std::size_t(img.width) * std::size_t(img.height) * 3);
  cv::Mat out(img.height, img.width, CV_8UC3, img.rgb.data());
  cv::cvtColor(bgr, out, cv::COLOR_BGR2RGB);
  return img;
}

}  // namespace rlnav::render
