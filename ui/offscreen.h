#pragma once

// Headless rendering of a clip to an image sequence (kinevo-cli render): the
// editor's own Vulkan renderer in offscreen mode — no window, surface or
// display — so a frame looks as the viewport shows it.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/status.h"
#include "core/project/project.h"
#include "ui/renderer.h"
#include "ui/scene_mesh.h"

namespace kinevo::ui {

struct RenderRequest {
  std::string clip;     // a clip of the project
  int first_frame = 0;  // inclusive, 0 .. clip.FrameCount() - 1
  int last_frame = 0;   // inclusive, >= first_frame
  // Output path; a run of '#' is replaced by the zero-padded frame number
  // ("out/frame_####.png" -> "out/frame_0007.png"). The extension picks the
  // format: .png (8-bit sRGB RGB) or .exr (half-float linear RGB).
  std::string output;
  int width = 1280;
  int height = 720;
  // A scene camera by name; empty: an automatic camera that frames the clip's
  // character over the whole frame range (FrameBounds).
  std::string camera;
  // The editor's viewport camera (Render menu): when set it is used instead
  // of `camera`, with its field of view and the image's aspect.
  std::optional<OrbitCamera> view_camera;
};

// The camera a render uses: view and projection for the image's aspect.
struct RenderCamera {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};
  glm::vec3 eye{0.0f};
};

// FramePath("out/f_####.png", 7) == "out/f_0007.png"; the frame number is
// wider than the run of '#' when it must be. No '#': the path as given.
std::string FramePath(std::string_view pattern, int frame);

// World-space bounds of the character's joints (padded by the drawn joint
// radius) over frames [first, last] of the clip.
void ClipBounds(const core::Project& project, const core::Clip& clip, int first, int last,
                glm::vec3* lo, glm::vec3* hi);

// Poses of every character at clip time t, as the editor shows them with the
// clip selected: the clip's character plays the clip, the others follow the
// timeline.
std::vector<std::vector<float>> PosesAt(const core::Project& project, const core::Clip& clip,
                                        float t);

// Checks the request against the project (clip, frame range, size, camera,
// output extension and directory) without rendering or creating anything;
// the message names the offending argument and value. The output directory
// passes when it exists and is writable, or when the nearest existing folder
// above it is writable (RenderClipFrames creates the rest).
core::Status ValidateRenderRequest(const core::Project& project, const RenderRequest& request);

// The one frame loop of kinevo-cli render and the editor's Render menu.
// Renders and writes frames first..last with an offscreen renderer of its
// own (safe on a worker thread: it shares no Vulkan object with the
// editor's window renderer). `on_frame` (optional) is called after each file
// is written. Creates the output directory when it is missing. With `stop`,
// the loop checks it before each frame and returns Ok early once it is true
// (the caller knows it cancelled; the files written so far stay).
core::Status RenderClipFrames(
    const core::Project& project, const RenderRequest& request,
    const std::function<void(int frame, const std::string& path)>& on_frame = {},
    const std::atomic<bool>* stop = nullptr);

// Writes an offscreen image: PNG as 8-bit RGB of the display values, EXR as
// half-float RGB converted to linear light.
core::Status WriteRenderedImage(const RgbaFloatImage& image, const std::string& path);

}  // namespace kinevo::ui
