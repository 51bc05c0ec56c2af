// glTF 2.0 export of clips: File > Export and `kinevo-cli export`.
//
// What is written, per exported character: its skeleton as a node hierarchy
// (each node's TRS is the joint's local transform in the rest pose, i.e. with
// every DOF at its default), a skin whose inverse bind matrices are the rest
// pose's, and a generated box figure skinned rigidly to it, so any viewer
// shows a moving figure. One glTF animation per clip, named after the clip
// (clips are never merged), with one rotation channel per joint that has
// rotational DOFs (the quaternion rest_rotation * EulerToQuat(order, dofs))
// and a translation channel per joint with translational DOFs (the root).
//
// Keys: a channel whose curves are piecewise constant is written with STEP
// keys at the curve keys; a channel whose curves are piecewise linear and that
// glTF reproduces exactly (a translation, or a rotation in which at most one
// DOF moves) with LINEAR keys at the curve keys. Everything else (bezier,
// easing, several Euler DOFs composed into a quaternion) is sampled at the
// clip's frame rate and reduced greedily (see key_reduction.h) while every DOF
// stays within the tolerance at every frame, so bounce and elastic easing
// survive. Every channel's error is checked frame by frame in DOF space
// (decoding the written keys exactly as ImportGltf does); a channel that fails
// the check falls back to resampling, and resampled keys are added back until
// it passes.
//
// Each joint node, the skin and each animation carry a "kinevo" object in
// their extras (Euler order, DOF limits, frame rate, loop), which ImportGltf
// uses to rebuild the very same skeleton and clips. Environment channels are
// not exported.
#pragma once

#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/project/project.h"

namespace kinevo::core {

struct GltfExportOptions {
  // Clips to export, by name; empty exports every clip of the project. The
  // characters those clips animate are exported (all characters when the
  // project has no clips).
  std::vector<std::string> clips;
  // Export the project's timeline instead of clips: one animation named
  // "timeline" over every character a track animates (strips, blends and
  // weights baked at the timeline's frame rate, then reduced as any clip),
  // from the timeline's start. `clips` is ignored.
  bool timeline = false;
  // The largest error allowed at any frame: radians for rotational DOFs
  // (default 0.1 degree), metres for translational DOFs (default 0.1 mm).
  float rotation_tolerance = 0.1f * 3.14159265f / 180.0f;
  float translation_tolerance = 1e-4f;
  // Clients such as Blender interpolate rotation keys by nlerp, not glTF's
  // slerp: keys are kept close enough that the two put no joint more than
  // this far apart (metres). Costs keys on fast rotations only; 0 disables.
  float nlerp_tolerance = 1e-4f;
  // A joint's rotation tolerance is tightened so that its error moves no
  // joint below it by more than this (metres); 0 keeps rotation_tolerance.
  float position_tolerance = 2e-4f;
  // Bake: every channel gets a key at every frame (and between frames where
  // nlerp needs one), for clients or pipelines that want the motion sampled
  // rather than thinned. Exact at the frames.
  bool bake = false;
  // Generate and skin the box figure (otherwise only nodes, skin, animations).
  bool generate_mesh = true;
  // For .gltf: embed the binary buffer as a base64 data URI instead of
  // writing "<name>.bin" beside the file. Ignored for .glb.
  bool embed_buffers = false;
};

// Counts of what an export wrote, for tests, benchmarks and the CLI's report.
struct GltfExportStats {
  int animations = 0;
  int channels = 0;
  int step_channels = 0;            // written exactly with STEP keys
  int linear_channels = 0;          // written exactly with LINEAR keys at curve keys
  int resampled_channels = 0;       // sampled at the frame rate and reduced
  long long keys = 0;               // keyframes written over all channels
  long long frames = 0;             // frames that resampled channels would have without reduction
  double max_rotation_error = 0.0;  // radians, largest DOF error at any frame
  double max_translation_error = 0.0;  // metres
};

// A glTF document before it is written: the JSON text and the binary buffer.
struct GltfDocument {
  std::string json;
  std::string bin;
  GltfExportStats stats;
};

// Builds the document. `bin_uri` names the external buffer file for .gltf;
// empty embeds the buffer as a data URI when `embed` is set, or leaves the
// buffer without a URI (the GLB BIN chunk) otherwise.
Expected<GltfDocument> BuildGltf(const Project& project, const GltfExportOptions& options,
                                 const std::string& bin_uri, bool embed);
// The GLB container (12-byte header, JSON chunk, BIN chunk, 4-byte aligned).
std::string PackGlb(const GltfDocument& document);

// Writes `path` as .glb or .gltf according to its extension (case-insensitive;
// anything else is refused). A .gltf gets "<stem>.bin" beside it unless
// options.embed_buffers. Files are written atomically. `stats`, when given,
// receives the counts.
Status ExportGltf(const Project& project, const GltfExportOptions& options, const std::string& path,
                  GltfExportStats* stats = nullptr);

}  // namespace kinevo::core
