#include "learn/classifier/motion_source.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "core/io/motion_file.h"

namespace kinevo::learn {

namespace {

std::string Seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f s", t);
  return buf;
}

// The other side's joint name, or "" for a centre-line joint.
std::string PartnerJoint(const std::string& joint) {
  static constexpr std::pair<std::string_view, std::string_view> kPrefixes[] = {
      {"l_", "r_"},      {"r_", "l_"},      {"left", "right"},
      {"right", "left"}, {"Left", "Right"}, {"Right", "Left"}};
  for (const auto& [from, to] : kPrefixes) {
    if (joint.starts_with(from)) return std::string(to) + joint.substr(from.size());
  }
  if (joint.ends_with("_l")) return joint.substr(0, joint.size() - 2) + "_r";
  if (joint.ends_with("_r")) return joint.substr(0, joint.size() - 2) + "_l";
  return "";
}

}  // namespace

core::JointMap JointMapByName(const core::Skeleton& source, const core::Skeleton& target) {
  core::JointMap map = core::DefaultJointMap(source, target);
  for (int j = 0; j < target.JointCount(); ++j) {
    const std::string& name = target.joint(j).name;
    if (!map.contains(name) && source.FindJoint(name) >= 0) map[name] = name;
  }
  return map;
}

core::Expected<std::vector<NamedMotion>> LoadCaptureMotions(const std::string& path,
                                                            const core::Skeleton& target,
                                                            const std::string& target_name,
                                                            const core::JointMap& map) {
  core::Expected<core::ImportResult> imported = core::ImportMotionFile(path);
  if (!imported.ok()) return imported.status();
  if (imported->clips.empty()) return core::Status::Error(path + ": holds no animation");
  std::vector<NamedMotion> motions;
  for (const core::Clip& clip : imported->clips) {
    const int c = imported->FindCharacter(clip.character);
    if (c < 0) {
      return core::Status::Error(path + ": clip \"" + clip.name + "\" has no character");
    }
    const core::Skeleton& source = imported->characters[static_cast<size_t>(c)].skeleton;
    const core::JointMap joints = map.empty() ? JointMapByName(source, target) : map;
    auto retargeted = core::RetargetClip(clip, source, target, target_name, joints);
    if (!retargeted.ok()) {
      return core::Status::Error(path + ": cannot retarget clip \"" + clip.name + "\" onto " +
                                 target_name + ": " + retargeted.message());
    }
    auto baked = core::Bake(*retargeted, target);
    if (!baked.ok()) return core::Status::Error(path + ": " + baked.message());
    motions.push_back({clip.name, std::move(baked).value()});
  }
  return motions;
}

core::Expected<core::BakedClip> CutWindow(const core::BakedClip& clip, double start, double end) {
  const double duration = (clip.frame_count() - 1) / static_cast<double>(clip.frame_rate());
  // Frame positions are bounded in double before they become ints: a window
  // ending at 1.4e8 s rounded to 2^32 + 5 frames, which int wrapped to frame 5.
  const double n = static_cast<double>(clip.frame_count());
  const bool inside =
      start >= 0 && start * clip.frame_rate() < n && (end < 0 || end * clip.frame_rate() < n);
  const int first = inside ? static_cast<int>(std::lround(start * clip.frame_rate())) : 0;
  const int last = !inside || end < 0 ? clip.frame_count() - 1
                                      : static_cast<int>(std::lround(end * clip.frame_rate()));
  if (!inside || first >= clip.frame_count() || last >= clip.frame_count() || last <= first) {
    return core::Status::Error("the window " + Seconds(start) + " to " +
                               (end < 0 ? std::string("the end") : Seconds(end)) +
                               " does not lie inside the motion (0 to " + Seconds(duration) +
                               ") or holds fewer than 2 frames");
  }
  return clip.WithValues(std::vector<float>(
      clip.values().begin() + static_cast<ptrdiff_t>(first) * clip.channel_count(),
      clip.values().begin() + static_cast<ptrdiff_t>(last + 1) * clip.channel_count()));
}

MirrorMap MirrorMapFromNames(const core::Skeleton& skeleton,
                             const std::vector<std::string>& section_names) {
  MirrorMap map;
  const int n = skeleton.DofCount();
  map.partner.resize(static_cast<size_t>(n));
  map.sign.assign(static_cast<size_t>(n), 1.0f);
  for (int d = 0; d < n; ++d) {
    const std::string& name = skeleton.dof(d).name;
    const size_t dot = name.rfind('.');
    const std::string joint = dot == std::string::npos ? name : name.substr(0, dot);
    const std::string suffix = dot == std::string::npos ? "" : name.substr(dot);
    map.partner[static_cast<size_t>(d)] = d;
    if (const std::string other = PartnerJoint(joint); !other.empty()) {
      const int p = skeleton.FindDof(other + suffix);
      if (p >= 0) map.partner[static_cast<size_t>(d)] = p;
    }
    if (suffix == ".ry" || suffix == ".rz" || suffix == ".tx")
      map.sign[static_cast<size_t>(d)] = -1;
  }
  // A one-sided match (l_x.rz exists, r_x.rz does not) would break the
  // involution: such DOFs stay on their own side.
  for (int d = 0; d < n; ++d) {
    const int p = map.partner[static_cast<size_t>(d)];
    if (map.partner[static_cast<size_t>(p)] != d) map.partner[static_cast<size_t>(d)] = d;
  }
  for (const std::string& s : section_names) {
    if (s.starts_with("left_")) {
      const std::string right = "right_" + s.substr(5);
      if (std::find(section_names.begin(), section_names.end(), right) != section_names.end()) {
        map.section_pairs.emplace_back(s, right);
      }
    }
  }
  return map;
}

}  // namespace kinevo::learn
