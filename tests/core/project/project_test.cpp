// Project: clip lookup, the skeleton a clip addresses, validation messages,
// and exact equality that sees every field (what the undo tests rely on).
#include "core/project/project.h"
#include "core/skeleton/skeleton_builder.h"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

constexpr glm::quat kNoRotation{1.0f, 0.0f, 0.0f, 0.0f};

Skeleton HeroSkeleton() {
  SkeletonBuilder s_builder;
  const int hips =
      s_builder.AddJoint("hips", -1, {0.0f, 1.0f, 0.0f}, kNoRotation, RotationOrder::kXYZ,
                         {DofSpec{DofKind::kTranslateY, -2.0f, 2.0f, 0.0f},
                          DofSpec{DofKind::kRotateY, -3.0f, 3.0f, 0.0f}});
  s_builder.AddJoint("knee", hips, {0.0f, -0.5f, 0.0f}, kNoRotation, RotationOrder::kXYZ,
                     {DofSpec{DofKind::kRotateX, -0.1f, 2.5f, 0.0f}});
  Skeleton s = s_builder.Build().value();
  return s;
}

// A Skeleton is read-only: an edit rebuilds the hero's through a builder.
template <typename Edit>
void EditSkeleton(Project& p, Edit edit) {
  SkeletonBuilder builder(p.scene.characters[0].skeleton);
  edit(builder);
  p.scene.characters[0].skeleton = builder.Build().value();
}

Project MakeProject() {
  Project p;
  p.name = "test";
  p.scene.AddCharacter("hero", HeroSkeleton());
  p.scene.AddProp("box", PropKind::kBox, {1.0f, 0.0f, 0.0f}, glm::vec3(0.5f));
  p.scene.AddCamera("cam", {0.0f, 1.0f, 5.0f}, kNoRotation);
  Clip walk;
  walk.name = "walk";
  walk.character = "hero";
  walk.GetOrAddChannel("knee.rx").curve =
      Curve({MakeKey(0.0f, 0.0f), MakeKey(0.5f, 1.0f), MakeKey(1.0f, 0.0f)});
  walk.GetOrAddChannel("box.height", ChannelKind::kEnvironment).curve =
      Curve({MakeKey(0.0f, 0.3f)});
  p.clips.push_back(walk);
  Clip wind;  // environment only: needs no character
  wind.name = "wind";
  wind.GetOrAddChannel("wind.speed", ChannelKind::kEnvironment).curve =
      Curve({MakeKey(0.0f, 1.0f)});
  p.clips.push_back(wind);
  Track track;
  track.name = "main";
  track.character = "hero";
  ClipStrip strip;
  strip.clip = "walk";
  strip.length = 2.0f;
  track.strips.push_back(strip);
  strip.start = 2.0f;
  track.strips.push_back(strip);
  p.timeline.tracks.push_back(track);
  return p;
}

TEST(Project, FindClip) {
  const Project p = MakeProject();
  EXPECT_EQ(p.FindClip("walk"), 0);
  EXPECT_EQ(p.FindClip("wind"), 1);
  EXPECT_EQ(p.FindClip("run"), -1);
}

TEST(Project, SkeletonForNamesTheCharactersSkeleton) {
  const Project p = MakeProject();
  EXPECT_EQ(p.SkeletonFor(p.clips[0]), &p.scene.characters[0].skeleton);
  EXPECT_EQ(p.SkeletonFor(p.clips[1]), nullptr);
}

// ---- Validate ----

void ExpectError(const Project& p, const std::string& fragment) {
  const Status s = p.Validate();
  ASSERT_FALSE(s.ok()) << "expected: " << fragment;
  EXPECT_NE(s.message().find(fragment), std::string::npos) << s.message();
}

TEST(ProjectValidate, AcceptsValidProject) {
  const Status s = MakeProject().Validate();
  EXPECT_TRUE(s.ok()) << s.message();
}

TEST(ProjectValidate, SceneErrorsArePrefixed) {
  Project p = MakeProject();
  p.scene.nodes[1].name = "hero";
  ExpectError(p, "scene: node 1 'hero': another node has the same name");
}

TEST(ProjectValidate, DuplicateClipName) {
  Project p = MakeProject();
  p.clips[1].name = "walk";
  ExpectError(p, "clip 1 'walk': another clip has the same name");
}

TEST(ProjectValidate, EmptyClipName) {
  Project p = MakeProject();
  p.clips[1].name.clear();
  ExpectError(p, "clip 1: empty name");
}

TEST(ProjectValidate, ClipOfMissingCharacter) {
  Project p = MakeProject();
  p.clips[0].character = "villain";
  ExpectError(p, "clip 0 'walk': character 'villain' is not in the scene");
}

TEST(ProjectValidate, ClipErrorsAreNamed) {
  Project p = MakeProject();
  p.clips[0].channels[0].target = "elbow.rx";
  ExpectError(p, "clip \"walk\" channel 0 (\"elbow.rx\")");
  p = MakeProject();
  p.clips[0].duration = 0.0f;
  ExpectError(p, "clip \"walk\": duration");
}

TEST(ProjectValidate, TimelineRange) {
  Project p = MakeProject();
  p.timeline.end = p.timeline.start;
  ExpectError(p, "timeline: range [0, 0] must be finite with end > start");
  p = MakeProject();
  p.timeline.frame_rate = 0.0f;
  ExpectError(p, "timeline: frame rate 0 must be > 0");
}

TEST(ProjectValidate, TrackOfMissingCharacter) {
  Project p = MakeProject();
  p.timeline.tracks[0].character = "walker";
  ExpectError(p, "timeline track 0 'main': character 'walker' is not in the scene");
}

TEST(ProjectValidate, TrackWeight) {
  Project p = MakeProject();
  p.timeline.tracks[0].weight = 1.5f;
  ExpectError(p, "timeline track 0 'main': weight 1.5 must lie in [0, 1]");
}

TEST(ProjectValidate, StripOfMissingClip) {
  Project p = MakeProject();
  p.timeline.tracks[0].strips[1].clip = "run";
  ExpectError(p, "timeline track 0 'main' strip 1: clip 'run' does not exist");
}

TEST(ProjectValidate, StripNumbers) {
  Project p = MakeProject();
  p.timeline.tracks[0].strips[0].speed = 0.0f;
  ExpectError(p, "timeline track 0 'main' strip 0 ('walk'): speed 0 must be > 0");
}

TEST(ProjectValidate, UnsortedStrips) {
  Project p = MakeProject();
  p.timeline.tracks[0].strips[1].start = -1.0f;
  ExpectError(p, "timeline track 0 'main' strip 1: strips must be sorted by start (-1 < 0)");
}

// ---- Equality sees every field ----

TEST(ProjectEquality, EqualCopies) {
  const Project a = MakeProject();
  const Project b = MakeProject();
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a != b);
}

TEST(ProjectEquality, EveryFieldCounts) {
  const std::vector<std::pair<const char*, std::function<void(Project&)>>> edits = {
      {"name", [](Project& p) { p.name = "other"; }},
      {"node position", [](Project& p) { p.scene.nodes[0].position.x = 1e-7f; }},
      {"node pivot", [](Project& p) { p.scene.nodes[1].pivot.z = 0.5f; }},
      {"node visible", [](Project& p) { p.scene.nodes[2].visible = false; }},
      {"character name", [](Project& p) { p.scene.characters[0].name = "h"; }},
      {"character node", [](Project& p) { p.scene.characters[0].node = 2; }},
      {"joint rest translation",
       [](Project& p) {
         EditSkeleton(p, [](SkeletonBuilder& b) {
           b.SetRestTransform(1,
                              {b.joint(1).rest_translation.x, -0.4f, b.joint(1).rest_translation.z},
                              b.joint(1).rest_rotation);
         });
       }},
      {"joint rest rotation",
       [](Project& p) {
         EditSkeleton(p, [](SkeletonBuilder& b) {
           b.SetRestTransform(0, b.joint(0).rest_translation, glm::quat(0.0f, 1.0f, 0.0f, 0.0f));
         });
       }},
      {"joint order",
       [](Project& p) {
         EditSkeleton(p, [](SkeletonBuilder& b) { b.SetRotationOrder(1, RotationOrder::kZYX); });
       }},
      {"joint name",
       [](Project& p) { EditSkeleton(p, [](SkeletonBuilder& b) { b.SetJointName(1, "k"); }); }},
      {"dof min",
       [](Project& p) {
         EditSkeleton(p, [](SkeletonBuilder& b) { b.SetDofLimits(2, -0.2f, b.dof(2).max); });
       }},
      {"dof max",
       [](Project& p) {
         EditSkeleton(p, [](SkeletonBuilder& b) { b.SetDofLimits(2, b.dof(2).min, 2.0f); });
       }},
      {"dof default",
       [](Project& p) { EditSkeleton(p, [](SkeletonBuilder& b) { b.SetDofDefault(1, 0.1f); }); }},
      {"dof name",
       [](Project& p) { EditSkeleton(p, [](SkeletonBuilder& b) { b.SetDofName(0, "x"); }); }},
      {"extra joint",
       [](Project& p) {
         EditSkeleton(p, [](SkeletonBuilder& b) {
           b.AddJoint("ankle", 1, glm::vec3(0.0f), kNoRotation, RotationOrder::kXYZ,
                      std::vector<DofSpec>{});
         });
       }},
      {"prop size", [](Project& p) { p.scene.props[0].size.x = 0.6f; }},
      {"prop kind", [](Project& p) { p.scene.props[0].kind = PropKind::kTarget; }},
      {"camera fov", [](Project& p) { p.scene.cameras[0].fov_y = 0.9f; }},
      {"clip duration", [](Project& p) { p.clips[0].duration = 2.0f; }},
      {"clip key value",
       [](Project& p) {
         Key k = p.clips[0].channels[0].curve.key(1);
         k.value = 1.5f;
         p.clips[0].channels[0].curve.SetKey(1, k);
       }},
      {"clip channel kind", [](Project& p) { p.clips[1].channels[0].kind = ChannelKind::kDof; }},
      {"curve extrapolation",
       [](Project& p) { p.clips[0].channels[0].curve.set_extrapolation(Extrapolation::kCycle); }},
      {"timeline end", [](Project& p) { p.timeline.end = 5.0f; }},
      {"timeline mode", [](Project& p) { p.timeline.mode = PlayMode::kPingPong; }},
      {"track mute", [](Project& p) { p.timeline.tracks[0].mute = true; }},
      {"strip blend", [](Project& p) { p.timeline.tracks[0].strips[1].blend_in = 0.25f; }},
      {"strip loop", [](Project& p) { p.timeline.tracks[0].strips[0].loop_clip = false; }},
  };
  const Project original = MakeProject();
  for (const auto& [what, edit] : edits) {
    Project changed = MakeProject();
    edit(changed);
    EXPECT_FALSE(changed == original) << what;
    EXPECT_FALSE(original == changed) << what;
  }
}

}  // namespace
}  // namespace kinevo::core
