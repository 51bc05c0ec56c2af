#pragma once

// Writing rendered images with OpenImageIO: PNG (8-bit RGB) or, by the
// file's extension, anything OIIO writes (EXR is stored as half float).

#include <string>

#include "core/base/status.h"
#include "ui/renderer.h"

namespace kinevo::ui {

// Writes the RGB channels of `image` (alpha is dropped: the window has no
// meaningful alpha). Errors name the file and OIIO's reason.
core::Status WriteImage(const Rgba8Image& image, const std::string& path);

}  // namespace kinevo::ui
