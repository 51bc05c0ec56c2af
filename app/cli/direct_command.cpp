#include "app/cli/direct_command.h"

#include <chrono>
#include <cstdio>
#include <string>

#include "app/cli/cli_args.h"
#include "core/command/command.h"
#include "core/direct/solver.h"
#include "core/project/project_io.h"

namespace kinevo::app {

int RunDirectCommand(Args args) {
  std::string project_path, out_path;
  core::direct::SolveOptions options;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "-o" && has_value) {
      out_path = args[++i];
    } else if (a == "--fps" && has_value) {
      long long fps = 0;
      if (!ParseInt(args[++i], 1, 240, &fps)) return Fail("direct", "--fps expects 1-240");
      options.frame_rate = static_cast<float>(fps);
    } else if (a == "--horizon" && has_value) {
      double h = 0.0;
      if (!ParseDouble(args[++i], &h) || h <= 0.0 || h > 30.0)
        return Fail("direct", "--horizon expects seconds in (0, 30]");
      options.horizon = static_cast<float>(h);
    } else if (project_path.empty() && !a.starts_with("-")) {
      project_path = a;
    } else {
      return Fail("direct", "unexpected argument '" + std::string(a) +
                                "' (usage: direct PROJECT -o OUT.kinevo [--fps N] [--horizon S])");
    }
  }
  if (project_path.empty() || out_path.empty())
    return Fail("direct", "usage: direct PROJECT -o OUT.kinevo [--fps N] [--horizon S]");
  auto project = core::LoadProject(project_path);
  if (!project.ok()) return Fail("direct", project.message());
  const auto t0 = std::chrono::steady_clock::now();
  auto solved = core::direct::SolveProject(*project, options, project_path);
  if (!solved.ok()) return Fail("direct", solved.message());
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  auto scene = core::direct::ReadDirectScene(project->extensions.at(core::direct::kExtensionName),
                                             project_path);
  std::fputs(solved->report.Text(*scene).c_str(), stdout);
  std::printf("solved %.1f s of motion for %zu characters in %.0f ms\n", solved->report.duration,
              solved->clips.size(), ms);
  core::UndoStack undo;
  if (core::Status s = undo.Execute(*project, core::direct::SolveCommand(std::move(solved->clips)));
      !s.ok())
    return Fail("direct", s.message());
  if (core::Status s = core::SaveProject(*project, out_path); !s.ok())
    return Fail("direct", s.message());
  std::printf("wrote %s\n", out_path.c_str());
  return 0;
}

}  // namespace kinevo::app
