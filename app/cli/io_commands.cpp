#include "app/cli/io_commands.h"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/cli/cli_args.h"
#include "core/io/gltf/gltf_export.h"
#include "core/io/retarget/retarget.h"
#include "core/project/project_io.h"
#include "session/import/import_command.h"

namespace kinevo::app {
namespace {

// Parses a positive number option value; false (with a message) otherwise.
bool ParsePositive(std::string_view text, double& out) {
  const std::string s(text);
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && out > 0.0;
}

}  // namespace

int RunExportCommand(Args args) {
  std::string project_path, out;
  core::GltfExportOptions options;
  bool all = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--clip" && has_value) {
      options.clips.emplace_back(args[++i]);
    } else if (a == "--all") {
      all = true;
    } else if ((a == "-o" || a == "--output") && has_value) {
      out = args[++i];
    } else if (a == "--embed") {
      options.embed_buffers = true;
    } else if (a == "--timeline") {
      options.timeline = true;
    } else if (a == "--bake") {
      options.bake = true;
    } else if (a == "--no-mesh") {
      options.generate_mesh = false;
    } else if (a == "--tolerance-deg" && has_value) {
      double v = 0;
      if (!ParsePositive(args[++i], v))
        return Fail("export", "--tolerance-deg needs a positive number");
      options.rotation_tolerance = static_cast<float>(v * 3.14159265358979 / 180.0);
    } else if (a == "--tolerance-mm" && has_value) {
      double v = 0;
      if (!ParsePositive(args[++i], v))
        return Fail("export", "--tolerance-mm needs a positive number");
      options.translation_tolerance = static_cast<float>(v / 1000.0);
    } else if (!a.empty() && a[0] != '-' && project_path.empty()) {
      project_path = a;
    } else {
      return Fail("export",
                  "unexpected argument '" + std::string(a) + "' (see 'kinevo-cli help export')");
    }
  }
  if (project_path.empty()) return Fail("export", "missing PROJECT");
  if (out.empty()) return Fail("export", "missing -o FILE.glb or -o FILE.gltf");
  if (!EndsWith(out, ".glb") && !EndsWith(out, ".gltf")) {
    return Fail("export", "'" + out + "': the output must end in .glb or .gltf");
  }
  if ((all ? 1 : 0) + (options.clips.empty() ? 0 : 1) + (options.timeline ? 1 : 0) != 1) {
    return Fail("export", "give either --all, --timeline or one or more --clip NAME");
  }
  auto project = core::LoadProject(project_path);
  if (!project.ok()) return Fail("export", project.message());
  for (const std::string& name : options.clips) {
    if (project->FindClip(name) < 0) {
      return Fail("export", project_path + ": no clip named '" + name + "'");
    }
  }
  core::GltfExportStats stats;
  if (core::Status s = core::ExportGltf(*project, options, out, &stats); !s.ok()) {
    return Fail("export", s.message());
  }
  std::printf(
      "exported %d animation%s, %d channels (%d step, %d linear, %d resampled), %lld keys to %s\n",
      stats.animations, stats.animations == 1 ? "" : "s", stats.channels, stats.step_channels,
      stats.linear_channels, stats.resampled_channels, stats.keys, out.c_str());
  std::printf("largest error: %.4f deg, %.4f mm\n",
              stats.max_rotation_error * 180.0 / 3.14159265358979,
              stats.max_translation_error * 1000.0);
  return 0;
}

int RunImportCommand(Args args) {
  std::string input, into, out, retarget, map_path;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--into" && has_value) {
      into = args[++i];
    } else if ((a == "-o" || a == "--output") && has_value) {
      out = args[++i];
    } else if (a == "--retarget" && has_value) {
      retarget = args[++i];
    } else if (a == "--map" && has_value) {
      map_path = args[++i];
    } else if (!a.empty() && a[0] != '-' && input.empty()) {
      input = a;
    } else {
      return Fail("import",
                  "unexpected argument '" + std::string(a) + "' (see 'kinevo-cli help import')");
    }
  }
  if (input.empty()) return Fail("import", "missing FILE (.gltf, .glb or .bvh)");
  if (out.empty()) return Fail("import", "missing -o OUT.kinevo");
  if (!map_path.empty() && retarget.empty())
    return Fail("import", "--map needs --retarget CHARACTER");

  core::Project project;
  if (!into.empty()) {
    auto loaded = core::LoadProject(into);
    if (!loaded.ok()) return Fail("import", loaded.message());
    project = std::move(loaded).value();
  }
  session::ImportOptions options;
  // A bare skeleton (a file without animation) still imports as a character.
  options.require_animation = false;
  if (!retarget.empty()) {
    if (project.scene.FindCharacter(retarget) < 0) {
      return Fail("import", (into.empty() ? std::string("the new project") : into) +
                                ": no character named '" + retarget + "' to retarget onto");
    }
    options.onto_character = retarget;
    if (!map_path.empty()) {
      auto user_map = core::LoadJointMap(map_path);
      if (!user_map.ok()) return Fail("import", user_map.message());
      options.joint_map = std::move(user_map).value();
    }
  }
  std::vector<std::string> warnings;
  auto command = session::BuildImportCommand(project, input, options, &warnings);
  for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (!command.ok()) return Fail("import", command.message());
  if (core::Status s = command.value()->Apply(project); !s.ok()) return Fail("import", s.message());

  if (core::Status s = core::SaveProject(project, out); !s.ok()) return Fail("import", s.message());
  std::printf("imported %s into %s: %zu character%s, %zu clip%s\n", input.c_str(), out.c_str(),
              project.scene.characters.size(), project.scene.characters.size() == 1 ? "" : "s",
              project.clips.size(), project.clips.size() == 1 ? "" : "s");
  return 0;
}

}  // namespace kinevo::app
