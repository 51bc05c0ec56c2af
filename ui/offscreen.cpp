#include "ui/offscreen.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include <OpenImageIO/imageio.h>
#include <glm/gtc/matrix_transform.hpp>

#include "core/clip/clip.h"
#include "core/timeline/timeline.h"

namespace kinevo::ui {
namespace {

// Largest drawn radius around a joint (the selected joint's sphere).
constexpr float kJointPad = 0.06f;

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::filesystem::path OutputDirectory(const std::string& output) {
  std::filesystem::path dir = std::filesystem::path(output).parent_path();
  return dir.empty() ? std::filesystem::path(".") : dir;
}

// The output directory exists and is writable, or can be created: the
// nearest existing path above it is a writable folder.
core::Status CheckOutputDirectory(const std::string& output) {
  const std::filesystem::path dir = OutputDirectory(output);
  std::error_code ec;
  std::filesystem::path existing = dir;
  while (!std::filesystem::exists(existing, ec) && existing.has_relative_path() &&
         existing.has_parent_path() && existing != existing.parent_path()) {
    existing = existing.parent_path();
  }
  if (!std::filesystem::exists(existing, ec)) existing = ".";  // a relative path's first part
  if (!std::filesystem::is_directory(existing, ec)) {
    return core::Status::Error("-o " + output + ": cannot create the output directory '" +
                               dir.string() + "': '" + existing.string() + "' is not a folder");
  }
  if (::access(existing.c_str(), W_OK) != 0) {
    return core::Status::Error(
        "-o " + output + ": the output directory '" + dir.string() + "' is not writable" +
        (existing == dir ? std::string() : " ('" + existing.string() + "' is read-only)"));
  }
  return core::Status::Ok();
}

float FrameTime(const core::Clip& clip, int frame) {
  return std::min(static_cast<float>(frame) / clip.frame_rate, clip.duration);
}

RenderCamera CameraFor(const core::Project& project, const RenderRequest& request,
                       const core::Clip& clip) {
  const float aspect = static_cast<float>(request.width) / static_cast<float>(request.height);
  RenderCamera rc;
  if (request.view_camera) {
    rc.eye = request.view_camera->Eye();
    rc.view = request.view_camera->View();
    rc.projection = request.view_camera->Projection(aspect);
    return rc;
  }
  const core::Scene& scene = project.scene;
  for (const core::Camera& cam : scene.cameras) {
    if (request.camera.empty() || cam.name != request.camera) continue;
    // A scene camera looks along its node's -z with +y up (as in glTF).
    const glm::mat4 world = scene.WorldMatrices()[cam.node];
    rc.eye = glm::vec3(world[3]);
    const glm::vec3 forward = -glm::normalize(glm::vec3(world[2]));
    const glm::vec3 up = glm::normalize(glm::vec3(world[1]));
    rc.view = glm::lookAt(rc.eye, rc.eye + forward, up);
    rc.projection = glm::perspectiveRH_ZO(cam.fov_y, aspect, cam.near_plane, cam.far_plane);
    rc.projection[1][1] *= -1.0f;  // Vulkan clip space: y down
    return rc;
  }
  glm::vec3 lo, hi;
  ClipBounds(project, clip, request.first_frame, request.last_frame, &lo, &hi);
  const OrbitCamera orbit = FrameBounds(lo, hi, aspect, OrbitCamera{});
  rc.eye = orbit.Eye();
  rc.view = orbit.View();
  rc.projection = orbit.Projection(aspect);
  return rc;
}

}  // namespace

std::string FramePath(std::string_view pattern, int frame) {
  const size_t first = pattern.find('#');
  if (first == std::string_view::npos) return std::string(pattern);
  size_t last = first;
  while (last < pattern.size() && pattern[last] == '#') ++last;
  std::string number = std::to_string(frame);
  if (number.size() < last - first) number.insert(0, last - first - number.size(), '0');
  return std::string(pattern.substr(0, first)) + number + std::string(pattern.substr(last));
}

std::vector<std::vector<float>> PosesAt(const core::Project& project, const core::Clip& clip,
                                        float t) {
  const auto& chars = project.scene.characters;
  std::vector<std::vector<float>> poses(chars.size());
  for (size_t c = 0; c < chars.size(); ++c) {
    const core::Skeleton& sk = chars[c].skeleton;
    poses[c] = sk.DefaultPose();
    if (clip.character == chars[c].name) {
      const std::vector<int> map = core::ResolveDofChannels(clip, sk);
      core::SamplePose(clip, map, sk, t, poses[c]);
    } else {
      core::EvaluateTimeline(project.timeline, project.clips, chars[c].name, sk, t, poses[c]);
    }
  }
  return poses;
}

void ClipBounds(const core::Project& project, const core::Clip& clip, int first, int last,
                glm::vec3* lo, glm::vec3* hi) {
  *lo = glm::vec3(1e30f);
  *hi = glm::vec3(-1e30f);
  const core::Scene& scene = project.scene;
  const int c = scene.FindCharacter(clip.character);
  if (c < 0) return;
  const core::Character& ch = scene.characters[c];
  const glm::mat4 base = ch.node >= 0 ? scene.WorldMatrices()[ch.node] : glm::mat4(1.0f);
  const std::vector<int> map = core::ResolveDofChannels(clip, ch.skeleton);
  std::vector<float> q = ch.skeleton.DefaultPose();
  std::vector<glm::mat4> global(ch.skeleton.JointCount());
  for (int f = first; f <= last; ++f) {
    core::SamplePose(clip, map, ch.skeleton, FrameTime(clip, f), q);
    ch.skeleton.Forward(q, global);
    for (const glm::mat4& g : global) {
      const glm::vec3 p(base * g[3]);
      *lo = glm::min(*lo, p - kJointPad);
      *hi = glm::max(*hi, p + kJointPad);
    }
  }
}

core::Status ValidateRenderRequest(const core::Project& project, const RenderRequest& request) {
  const int ci = project.FindClip(request.clip);
  if (ci < 0) {
    std::string names;
    for (const core::Clip& c : project.clips) names += (names.empty() ? "" : ", ") + c.name;
    return core::Status::Error("--clip: the project has no clip '" + request.clip +
                               "' (clips: " + (names.empty() ? "none" : names) + ")");
  }
  const core::Clip& clip = project.clips[ci];
  const int last = clip.FrameCount() - 1;
  if (request.first_frame < 0 || request.last_frame < request.first_frame ||
      request.last_frame > last) {
    return core::Status::Error("--frames " + std::to_string(request.first_frame) + "-" +
                               std::to_string(request.last_frame) + ": clip '" + clip.name +
                               "' has frames 0-" + std::to_string(last) +
                               " and the range must be A-B with A <= B");
  }
  if (project.scene.FindCharacter(clip.character) < 0) {
    return core::Status::Error("--clip " + clip.name + ": the clip's character '" + clip.character +
                               "' is not in the scene");
  }
  if (request.width < 16 || request.height < 16 || request.width > 16384 ||
      request.height > 16384) {
    return core::Status::Error("--size " + std::to_string(request.width) + "x" +
                               std::to_string(request.height) + ": each side must be 16 to 16384");
  }
  if (!request.camera.empty()) {
    bool found = false;
    std::string names;
    for (const core::Camera& cam : project.scene.cameras) {
      found = found || cam.name == request.camera;
      names += (names.empty() ? "" : ", ") + cam.name;
    }
    if (!found) {
      return core::Status::Error("--camera: the scene has no camera '" + request.camera +
                                 "' (cameras: " + (names.empty() ? "none" : names) + ")");
    }
  }
  const std::string ext = LowerExtension(request.output);
  if (ext != ".png" && ext != ".exr") {
    return core::Status::Error("-o " + request.output +
                               ": the extension must be .png or .exr, got '" + ext + "'");
  }
  if (request.output.find('#') == std::string::npos && request.last_frame > request.first_frame) {
    return core::Status::Error("-o " + request.output +
                               ": several frames need a run of '#' for the frame number "
                               "(e.g. out/frame_####.png)");
  }
  return CheckOutputDirectory(request.output);
}

core::Status WriteRenderedImage(const RgbaFloatImage& image, const std::string& path) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return core::Status::Error("cannot write '" + path + "': " + OIIO::geterror());
  const size_t n = static_cast<size_t>(image.width) * image.height;
  bool ok = false;
  if (LowerExtension(path) == ".exr") {
    std::vector<float> rgb(n * 3);
    for (size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) rgb[i * 3 + k] = LinearFromDisplay(image.pixels[i * 4 + k]);
    }
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::HALF);
    spec.attribute("oiio:ColorSpace", "Linear");
    ok = out->open(path, spec) && out->write_image(OIIO::TypeDesc::FLOAT, rgb.data());
  } else {
    std::vector<uint8_t> rgb(n * 3);
    for (size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        const float v = std::clamp(image.pixels[i * 4 + k], 0.0f, 1.0f);
        rgb[i * 3 + k] = static_cast<uint8_t>(std::lround(v * 255.0f));
      }
    }
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    ok = out->open(path, spec) && out->write_image(OIIO::TypeDesc::UINT8, rgb.data());
  }
  ok = out->close() && ok;
  if (!ok) return core::Status::Error("cannot write '" + path + "': " + out->geterror());
  return core::Status::Ok();
}

core::Status RenderClipFrames(
    const core::Project& project, const RenderRequest& request,
    const std::function<void(int frame, const std::string& path)>& on_frame,
    const std::atomic<bool>* stop) {
  if (core::Status s = ValidateRenderRequest(project, request); !s) return s;
  const core::Clip& clip = project.clips[project.FindClip(request.clip)];
  if (stop != nullptr && stop->load(std::memory_order_relaxed)) return core::Status::Ok();

  const std::filesystem::path dir = OutputDirectory(request.output);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    return core::Status::Error("-o " + request.output + ": cannot create the output directory '" +
                               dir.string() + "'" + (ec ? ": " + ec.message() : ""));
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    return core::Status::Error("-o " + request.output + ": the output directory '" + dir.string() +
                               "' is not writable");
  }

  Renderer renderer;
  if (core::Status s = renderer.InitOffscreen(request.width, request.height); !s) return s;
  const RenderCamera cam = CameraFor(project, request, clip);
  const glm::mat4 view_proj = cam.projection * cam.view;
  RgbaFloatImage image;
  for (int f = request.first_frame; f <= request.last_frame; ++f) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) break;
    const std::vector<std::vector<float>> poses = PosesAt(project, clip, FrameTime(clip, f));
    const SceneGeometry geometry = BuildSceneGeometry(project, poses, Selection{});
    if (core::Status s = renderer.RenderOffscreen(geometry, view_proj, cam.eye, &image); !s) {
      return s;
    }
    const std::string path = FramePath(request.output, f);
    if (core::Status s = WriteRenderedImage(image, path); !s) return s;
    if (on_frame) on_frame(f, path);
  }
  return core::Status::Ok();
}

}  // namespace kinevo::ui
