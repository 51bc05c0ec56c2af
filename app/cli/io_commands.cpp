#include "app/cli/io_commands.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "app/cli/cli_args.h"
#include "core/io/gltf/gltf_export.h"
#include "core/base/atomic_file.h"
#include "core/io/retarget/retarget.h"
#include "core/io/retarget/rig_map.h"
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

namespace {

// "target <- source  confidence  reason" per entry, then what stayed
// unmapped and the overall confidence.
void PrintMapping(const session::ImportMapping& m, const core::JointMap& user_map,
                  const std::string& onto) {
  if (!m.refusal.empty()) {
    std::printf("automatic map refused (%s); using --map alone\n", m.refusal.c_str());
  }
  std::printf("joint map %s -> %s (target <- source, confidence):\n", m.source_character.c_str(),
              onto.c_str());
  std::map<std::string, const core::JointMapEntry*> automatic;
  for (const core::JointMapEntry& e : m.automatic.entries) automatic[e.target] = &e;
  for (const std::string& t : m.target_joints) {
    auto it = m.map.find(t);
    if (it == m.map.end()) continue;
    if (user_map.count(t)) {
      std::printf("  %-14s <- %-28s  --map\n", t.c_str(), it->second.c_str());
    } else {
      const core::JointMapEntry* e = automatic.at(t);
      std::printf("  %-14s <- %-28s  %.2f  %s\n", t.c_str(), it->second.c_str(), e->confidence,
                  e->reason.c_str());
    }
  }
  auto list = [](const char* what, const std::vector<std::string>& names) {
    std::string text;
    for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
    std::printf("%s (%zu): %s\n", what, names.size(), names.empty() ? "none" : text.c_str());
  };
  std::vector<std::string> unmapped_target;
  for (const std::string& t : m.target_joints) {
    if (!m.map.count(t)) unmapped_target.push_back(t);
  }
  std::set<std::string> used;
  for (const auto& [t, s] : m.map) used.insert(s);
  std::vector<std::string> unmapped_source;
  for (const std::string& s : m.automatic.unmapped_source) {
    if (!used.count(s)) unmapped_source.push_back(s);
  }
  list("unmapped target joints (kept at rest)", unmapped_target);
  list("unmapped source joints", unmapped_source);
  std::printf("skipped source joints (twist, finger, toe digit, facial, end): %zu\n",
              m.automatic.skipped_source.size());
  if (m.refusal.empty()) {
    std::printf("overall confidence: %.2f (1 = every joint mapped by name and hierarchy)\n",
                m.automatic.confidence);
  }
}

}  // namespace

int RunImportCommand(Args args) {
  std::string input, into, out, retarget, map_path, write_map;
  float reduce = 0.0f;
  bool foot_lock = true;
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
    } else if (a == "--write-map" && has_value) {
      write_map = args[++i];
    } else if (a == "--no-foot-lock") {
      foot_lock = false;
    } else if (a == "--reduce" && has_value) {
      const std::string text(args[++i]);
      char* end = nullptr;
      reduce = std::strtof(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !(reduce >= 0.0f) || !std::isfinite(reduce)) {
        return Fail("import", "--reduce expects a tolerance >= 0 (degrees / millimetres), got '" +
                                  text + "'");
      }
    } else if (!a.empty() && a[0] != '-' && input.empty()) {
      input = a;
    } else {
      return Fail("import",
                  "unexpected argument '" + std::string(a) + "' (see 'kinevo-cli help import')");
    }
  }
  if (input.empty()) return Fail("import", "missing FILE (.gltf, .glb, .bvh, .fbx, .dae, ...)");
  if (out.empty()) return Fail("import", "missing -o OUT.kinevo");
  if (!map_path.empty() && retarget.empty())
    return Fail("import", "--map needs --retarget CHARACTER");
  if (!write_map.empty() && retarget.empty())
    return Fail("import", "--write-map needs --retarget CHARACTER");

  core::Project project;
  if (!into.empty()) {
    auto loaded = core::LoadProject(into);
    if (!loaded.ok()) return Fail("import", loaded.message());
    project = std::move(loaded).value();
  }
  session::ImportOptions options;
  // A bare skeleton (a file without animation) still imports as a character.
  options.require_animation = false;
  options.reduce_tolerance = reduce;
  options.foot_lock = foot_lock;
  if (!retarget.empty()) {
    if (project.scene.FindCharacter(retarget) < 0) {
      return Fail("import", (into.empty() ? std::string("the new project") : into) +
                                ": no character named '" + retarget + "' to retarget onto");
    }
    options.onto_character = retarget;
    core::JointMap user_map;
    if (!map_path.empty()) {
      auto loaded_map = core::LoadJointMap(map_path);
      if (!loaded_map.ok()) return Fail("import", loaded_map.message());
      user_map = std::move(loaded_map).value();
    }
    auto mapping = session::MapImport(project, input, retarget, user_map);
    if (!mapping.ok()) return Fail("import", mapping.message());
    if (!mapping->refusal.empty() && user_map.empty()) return Fail("import", mapping->refusal);
    PrintMapping(*mapping, user_map, retarget);
    if (!write_map.empty()) {
      if (core::Status s =
              core::WriteFileAtomic(write_map, core::JointMapToJson(mapping->map), false);
          !s.ok()) {
        return Fail("import", s.message());
      }
      std::printf("wrote the joint map to %s (edit it, then import with --map)\n",
                  write_map.c_str());
    }
    options.joint_map = mapping->map;
    options.auto_map = false;
  }
  std::vector<std::string> warnings;
  auto command = session::BuildImportCommand(project, input, options, &warnings);
  for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (!command.ok()) return Fail("import", command.message());
  const size_t clips_before = project.clips.size();
  if (core::Status s = command.value()->Apply(project); !s.ok()) return Fail("import", s.message());

  if (core::Status s = core::SaveProject(project, out); !s.ok()) return Fail("import", s.message());
  if (reduce > 0.0f) {
    size_t keys = 0, frames = 0;
    for (size_t i = clips_before; i < project.clips.size(); ++i) {
      const core::Clip& clip = project.clips[i];
      for (const core::Channel& ch : clip.channels) {
        keys += static_cast<size_t>(ch.curve.KeyCount());
        frames += static_cast<size_t>(clip.FrameCount());
      }
    }
    std::printf(
        "key reduction within %g degrees / mm: %zu keys left of %zu (%.1f %%)\n",
        static_cast<double>(reduce), keys, frames,
        frames == 0 ? 0.0 : 100.0 * static_cast<double>(keys) / static_cast<double>(frames));
  }
  std::printf("imported %s into %s: %zu character%s, %zu clip%s\n", input.c_str(), out.c_str(),
              project.scene.characters.size(), project.scene.characters.size() == 1 ? "" : "s",
              project.clips.size(), project.clips.size() == 1 ? "" : "s");
  return 0;
}

}  // namespace kinevo::app
