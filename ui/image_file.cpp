#include "ui/image_file.h"

#include <cstring>

#include <OpenImageIO/imageio.h>

namespace kinevo::ui {

core::Status WriteImage(const Rgba8Image& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0) {
    return core::Status::Error("cannot write '" + path + "': nothing was rendered");
  }
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return core::Status::Error("cannot write '" + path + "': " + OIIO::geterror());
  std::vector<uint8_t> rgb(static_cast<size_t>(image.width) * image.height * 3);
  for (size_t i = 0, n = static_cast<size_t>(image.width) * image.height; i < n; ++i) {
    std::memcpy(&rgb[i * 3], &image.pixels[i * 4], 3);
  }
  OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgb.data()) ||
      !out->close()) {
    return core::Status::Error("cannot write '" + path + "': " + out->geterror());
  }
  return core::Status::Ok();
}

}  // namespace kinevo::ui
