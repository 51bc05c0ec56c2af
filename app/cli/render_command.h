// `kinevo-cli render`: a clip as a PNG or EXR frame sequence, drawn headless
// by the editor's Vulkan renderer in offscreen mode (ui/offscreen.h). Built
// only when kinevo_ui is (KINEVO_HAVE_UI).
#pragma once

#include <span>
#include <string_view>

namespace kinevo::app {

// kinevo-cli render PROJECT --clip NAME --frames A-B -o out/frame_####.png|.exr
//                   [--size WxH] [--camera NAME]
int RunRenderCommand(std::span<const std::string_view> args);

}  // namespace kinevo::app
