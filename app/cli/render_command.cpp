#include "app/cli/render_command.h"

#include <chrono>
#include <cstdio>
#include <string>

#include "app/cli/cli_args.h"
#include "core/project/project_io.h"
#include "ui/offscreen.h"

namespace kinevo::app {
namespace {

// "A-B" or a single frame "A"; non-negative integers.
bool ParseFrames(std::string_view s, int* first, int* last) {
  int a = 0, b = 0;
  char dash = 0, extra = 0;
  const std::string str(s);
  const int n = std::sscanf(str.c_str(), "%d%c%d%c", &a, &dash, &b, &extra);
  if (n == 1) {
    *first = *last = a;
    return a >= 0;
  }
  if (n != 3 || dash != '-') return false;
  *first = a;
  *last = b;
  return a >= 0 && b >= 0;
}

bool ParseSize(std::string_view s, int* w, int* h) {
  char x = 0, extra = 0;
  const std::string str(s);
  return std::sscanf(str.c_str(), "%d%c%d%c", w, &x, h, &extra) == 3 && (x == 'x' || x == 'X');
}

}  // namespace

int RunRenderCommand(Args args) {
  std::string project_path;
  ui::RenderRequest request;
  bool have_frames = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--clip" && has_value) {
      request.clip = args[++i];
    } else if (a == "--frames" && has_value) {
      const std::string_view v = args[++i];
      if (!ParseFrames(v, &request.first_frame, &request.last_frame)) {
        return Fail("render",
                    "--frames '" + std::string(v) + "': expected A-B (e.g. 0-30) or one frame");
      }
      have_frames = true;
    } else if ((a == "-o" || a == "--output") && has_value) {
      request.output = args[++i];
    } else if (a == "--size" && has_value) {
      const std::string_view v = args[++i];
      if (!ParseSize(v, &request.width, &request.height)) {
        return Fail("render", "--size '" + std::string(v) + "': expected WxH (e.g. 1280x720)");
      }
    } else if (a == "--camera" && has_value) {
      request.camera = args[++i];
    } else if (!a.empty() && a[0] != '-' && project_path.empty()) {
      project_path = a;
    } else {
      return Fail("render",
                  "unexpected argument '" + std::string(a) + "' (see 'kinevo-cli help render')");
    }
  }
  if (project_path.empty()) return Fail("render", "missing PROJECT");
  if (request.clip.empty()) return Fail("render", "missing --clip NAME");
  if (request.output.empty()) return Fail("render", "missing -o OUT (e.g. -o out/frame_####.png)");
  auto project = core::LoadProject(project_path);
  if (!project.ok()) return Fail("render", project.message());
  if (!have_frames) {
    // The whole clip.
    const int ci = project->FindClip(request.clip);
    request.first_frame = 0;
    request.last_frame = ci >= 0 ? project->clips[ci].FrameCount() - 1 : 0;
  }
  if (core::Status s = ui::ValidateRenderRequest(*project, request); !s) {
    return Fail("render", project_path + ": " + s.message());
  }
  const auto start = std::chrono::steady_clock::now();
  int written = 0;
  core::Status s = ui::RenderClipFrames(*project, request, [&](int frame, const std::string& path) {
    std::printf("frame %d -> %s\n", frame, path.c_str());
    ++written;
  });
  if (!s) return Fail("render", s.message());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("rendered %d frame%s of '%s' at %dx%d in %.2f s\n", written, written == 1 ? "" : "s",
              request.clip.c_str(), request.width, request.height, seconds);
  return 0;
}

}  // namespace kinevo::app
