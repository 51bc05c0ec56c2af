#include "core/project/project.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <unordered_set>

namespace kinevo::core {
namespace {

// A number as messages show it ("0.5", not "0.500000").
std::string Num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", static_cast<double>(v));
  return buf;
}

// Field-by-field equality of the skeleton types, which declare no operator==
// themselves (kept here so that a later defaulted member operator== in
// skeleton.h cannot clash with a free one).
bool SameDof(const Dof& a, const Dof& b) {
  return a.name == b.name && a.joint == b.joint && a.kind == b.kind && a.min == b.min &&
         a.max == b.max && a.default_value == b.default_value;
}

bool SameJoint(const Joint& a, const Joint& b) {
  return a.name == b.name && a.parent == b.parent && a.rest_translation == b.rest_translation &&
         a.rest_rotation == b.rest_rotation && a.order == b.order &&
         a.rotation_dof == b.rotation_dof && a.translation_dof == b.translation_dof;
}

bool SameSkeleton(const Skeleton& a, const Skeleton& b) {
  if (a.JointCount() != b.JointCount() || a.DofCount() != b.DofCount()) return false;
  for (int i = 0; i < a.JointCount(); ++i) {
    if (!SameJoint(a.joint(i), b.joint(i))) return false;
  }
  for (int i = 0; i < a.DofCount(); ++i) {
    if (!SameDof(a.dof(i), b.dof(i))) return false;
  }
  return true;
}

bool SameCharacter(const Character& a, const Character& b) {
  return a.name == b.name && a.node == b.node && SameSkeleton(a.skeleton, b.skeleton);
}

bool SameScene(const Scene& a, const Scene& b) {
  if (a.nodes != b.nodes || a.props != b.props || a.cameras != b.cameras) return false;
  if (a.characters.size() != b.characters.size()) return false;
  for (size_t i = 0; i < a.characters.size(); ++i) {
    if (!SameCharacter(a.characters[i], b.characters[i])) return false;
  }
  return true;
}

std::string ClipLabel(int index, const Clip& clip) {
  return "clip " + std::to_string(index) + " '" + clip.name + "'";
}

}  // namespace

int Project::FindClip(std::string_view clip_name) const {
  for (size_t i = 0; i < clips.size(); ++i) {
    if (clips[i].name == clip_name) return static_cast<int>(i);
  }
  return -1;
}

const Skeleton* Project::SkeletonFor(const Clip& clip) const {
  const int c = scene.FindCharacter(clip.character);
  return c < 0 ? nullptr : &scene.characters[c].skeleton;
}

Status Project::Validate() const {
  if (Status s = scene.Validate(); !s) return Status::Error("scene: " + s.message());

  std::unordered_set<std::string> clip_names;
  const Skeleton no_skeleton;
  for (int i = 0; i < static_cast<int>(clips.size()); ++i) {
    const Clip& clip = clips[i];
    if (clip.name.empty()) return Status::Error("clip " + std::to_string(i) + ": empty name");
    if (!clip_names.insert(clip.name).second) {
      return Status::Error(ClipLabel(i, clip) + ": another clip has the same name");
    }
    const Skeleton* skeleton = SkeletonFor(clip);
    if (skeleton == nullptr) {
      // A clip of environment channels only needs no character.
      bool has_dof_channel = false;
      for (const Channel& ch : clip.channels) has_dof_channel |= ch.kind == ChannelKind::kDof;
      if (has_dof_channel) {
        return Status::Error(ClipLabel(i, clip) + ": character '" + clip.character +
                             "' is not in the scene");
      }
      skeleton = &no_skeleton;
    }
    if (Status s = ValidateClip(clip, *skeleton); !s) return s;  // names the clip
  }

  const Timeline& tl = timeline;
  if (!std::isfinite(tl.start) || !std::isfinite(tl.end) || !(tl.end > tl.start)) {
    return Status::Error("timeline: range [" + Num(tl.start) + ", " + Num(tl.end) +
                         "] must be finite with end > start");
  }
  if (!(tl.frame_rate > 0.0f) || !std::isfinite(tl.frame_rate)) {
    return Status::Error("timeline: frame rate " + Num(tl.frame_rate) + " must be > 0");
  }
  for (int k = 0; k < static_cast<int>(tl.tracks.size()); ++k) {
    const Track& track = tl.tracks[k];
    const std::string label = "timeline track " + std::to_string(k) + " '" + track.name + "'";
    if (scene.FindCharacter(track.character) < 0) {
      return Status::Error(label + ": character '" + track.character + "' is not in the scene");
    }
    if (!(track.weight >= 0.0f && track.weight <= 1.0f)) {
      return Status::Error(label + ": weight " + Num(track.weight) + " must lie in [0, 1]");
    }
    for (int s = 0; s < static_cast<int>(track.strips.size()); ++s) {
      const ClipStrip& strip = track.strips[s];
      const std::string strip_label = label + " strip " + std::to_string(s);
      if (FindClip(strip.clip) < 0) {
        return Status::Error(strip_label + ": clip '" + strip.clip + "' does not exist");
      }
      if (Status st = ValidateStrip(strip); !st) {
        return Status::Error(strip_label + " ('" + strip.clip + "'): " + st.message());
      }
      if (s > 0 && strip.start < track.strips[s - 1].start) {
        return Status::Error(strip_label + ": strips must be sorted by start (" + Num(strip.start) +
                             " < " + Num(track.strips[s - 1].start) + ")");
      }
    }
  }
  for (const auto& [ext_name, text] : extensions) {
    if (!IsExtensionName(ext_name)) {
      return Status::Error("extension '" + ext_name +
                           "': a name is 1-64 characters of a-z, 0-9, '_', '.', '-'");
    }
    if (text.empty()) return Status::Error("extension '" + ext_name + "': empty document");
  }
  return Status::Ok();
}

bool IsExtensionName(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
                    c == '-';
    if (!ok) return false;
  }
  return true;
}

bool operator==(const Project& a, const Project& b) {
  return a.name == b.name && SameScene(a.scene, b.scene) && a.clips == b.clips &&
         a.timeline == b.timeline && a.extensions == b.extensions;
}

}  // namespace kinevo::core
