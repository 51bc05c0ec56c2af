#include "core/crowd/crowd_document.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/crowd/crowd_animation.h"
#include "core/crowd/crowd_bake.h"
#include "core/direct/gait_fit.h"
#include "core/skeleton/skeleton.h"
#include "core/project/project.h"
#include "core/project/project_io.h"

namespace kinevo::core::crowd {
namespace {

const std::string kFigure6 = std::string(KINEVO_SOURCE_DIR) + "/assets/direct/figure6.kinevo";

void ExpectFailure(std::string_view text, const std::string& message) {
  auto spec = ReadCrowdSpec(text, "demo.kinevo /extensions/crowd");
  ASSERT_FALSE(spec.ok());
  EXPECT_EQ(spec.message(), message);
}

TEST(CrowdSpec, RefusesBadDocumentsNamingThePlace) {
  ExpectFailure(R"({"character": "anna", "clip": "walk", "count": 20000})",
                "demo.kinevo /extensions/crowd /count: expected an integer in [0, 10000], got "
                "20000");
  ExpectFailure(R"({"character": "anna", "clip": "walk", "colour": 1})",
                "demo.kinevo /extensions/crowd /colour: unknown key");
  ExpectFailure(R"({"clip": "walk"})",
                "demo.kinevo /extensions/crowd /: missing member \"character\"");
  ExpectFailure(R"({"character": "a", "clip": "w", "goal": {"x": 0, "z": 1}, "follow": "b"})",
                "demo.kinevo /extensions/crowd /: give at most one of \"goal\", \"path\" and "
                "\"follow\"");
  ExpectFailure(R"({"character": "a", "clip": "w", "path": [{"x": 0, "z": 1}]})",
                "demo.kinevo /extensions/crowd /path: expected 2 to 4096 points, got 1");
  ExpectFailure(R"({"character": "a", "clip": "w", "weights": {"cohesion": -1}})",
                "demo.kinevo /extensions/crowd /weights/cohesion: expected a number in [0, 100], "
                "got -1");
  ExpectFailure(R"({"character": "a", "clip": "w", "radius": 1, "neighbour_radius": 1})",
                "demo.kinevo /extensions/crowd /neighbour_radius: expected at least twice the "
                "radius (2.000000 m)");
}

TEST(CrowdSpec, RoundTripsExactly) {
  CrowdSpec spec;
  spec.count = 1234;
  spec.seed = 99;
  spec.character = "anna";
  spec.clip = "walk_anna";
  spec.spawn_centre = {1.5f, -2.0f};
  spec.spawn_size = {8.0f, 4.0f};
  spec.path = {{0, 0}, {3, 4}, {3, 9}};
  spec.speed = 1.1f;
  spec.weights.alignment = 0.25f;
  const std::string text = WriteCrowdSpec(spec);
  auto back = ReadCrowdSpec(text, "x");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(*back, spec);
  EXPECT_EQ(WriteCrowdSpec(*back), text);
}

class Figure6Crowd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto p = LoadProject(kFigure6);
    ASSERT_TRUE(p.ok()) << p.message();
    project_ = new Project(std::move(*p));
  }
  static void TearDownTestSuite() { delete project_; }
  static Project* project_;
};
Project* Figure6Crowd::project_ = nullptr;

TEST_F(Figure6Crowd, FollowsADirectedPathAndAvoidsItsProps) {
  CrowdSpec spec;
  spec.count = 120;
  spec.character = "anna";
  spec.clip = "walk_anna";
  spec.spawn_centre = {-9.0f, 0.0f};
  spec.spawn_size = {3.0f, 3.0f};
  spec.follow = "anna";
  auto flock = MakeFlock(spec, *project_);
  ASSERT_TRUE(flock.ok()) << flock.message();
  EXPECT_EQ(flock->size(), 120);
  spec.follow = "zed";
  auto missing = MakeFlock(spec, *project_);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.message(), "crowd: follow 'zed': the project directs no such character");

  // The door (-3.5, 0.15) and barrier (3.5, 0.15) stand across anna's lane:
  // the crowd walks around them, never through.
  int inside = 0;
  auto scene = direct::ReadDirectScene(project_->extensions.at("direct"), "figure6");
  ASSERT_TRUE(scene.ok());
  ASSERT_EQ(scene->props.size(), 2u);
  for (int step = 0; step < 600; ++step) {
    flock->Step(1.0f / 30.0f);
    for (const glm::vec2& p : flock->state().position)
      for (const direct::DirectProp& prop : scene->props) inside += prop.Contains(p);
  }
  EXPECT_EQ(inside, 0);
  float mean_x = 0.0f;
  for (const glm::vec2& p : flock->state().position) mean_x += p.x;
  EXPECT_GT(mean_x / 120.0f, 0.0f);  // past the door, toward anna's end at x = 7
}

TEST_F(Figure6Crowd, AgentsPlayTheGaitCycleAtTheirOwnPhase) {
  const Character& anna = project_->scene.characters[0];
  ASSERT_EQ(anna.name, "anna");
  const Clip* walk = nullptr;
  for (const Clip& c : project_->clips)
    if (c.name == "walk_anna") walk = &c;
  ASSERT_NE(walk, nullptr);
  auto body = CrowdBody::Build(anna.skeleton, *walk, "anna");
  ASSERT_TRUE(body.ok()) << body.message();
  EXPECT_GT(body->stride(), 0.8f);
  EXPECT_LT(body->stride(), 2.0f);
  EXPECT_GT(body->period(), 0.6f);

  // Two agents walking +X at 1 m/s and one standing, 3 m apart.
  AgentState agents;
  agents.position = {{0, 0}, {0, 3}, {0, 6}};
  agents.velocity = {{1, 0}, {1, 0}, {0, 0}};
  agents.path_s = {0, 0, 0};
  CrowdAnimation anim(&*body);
  anim.Reset(agents);
  const float dt = 0.1f;
  const float phase0 = anim.phases()[0];
  anim.Advance(agents, dt);
  // phase += speed * dt / stride; the standing agent keeps its phase.
  EXPECT_NEAR(anim.phases()[0], std::fmod(phase0 + dt / body->stride(), 1.0f), 1e-6f);
  EXPECT_FLOAT_EQ(anim.phases()[2], std::fmod(2 * 0.618034f, 1.0f));
  EXPECT_NEAR(anim.yaws()[0], 1.5707964f, 1e-5f);  // facing +X
  std::vector<glm::vec3> joints;
  anim.Pose(agents, &joints);
  const int n = body->JointCount();
  ASSERT_EQ(joints.size(), static_cast<size_t>(3 * n));
  // Every joint near its agent, above the ground, the root at hip height.
  for (int a = 0; a < 3; ++a) {
    for (int j = 0; j < n; ++j) {
      const glm::vec3 q = joints[static_cast<size_t>(a * n + j)];
      EXPECT_LT(glm::distance(glm::vec2(q.x, q.z), agents.position[static_cast<size_t>(a)]), 1.0f);
      EXPECT_GT(q.y, -0.05f);
    }
    EXPECT_GT(joints[static_cast<size_t>(a * n)].y, 0.6f);
  }
  // Different phases, different poses: agent 0 and 1 are not in step.
  float differ = 0.0f;
  for (int j = 0; j < n; ++j)
    differ = std::max(
        differ, std::abs(joints[static_cast<size_t>(j)].x - joints[static_cast<size_t>(n + j)].x));
  EXPECT_GT(differ, 0.05f);
}

TEST_F(Figure6Crowd, BakeRefusesBadChoicesNamingThem) {
  CrowdSpec spec;
  spec.count = 40;
  spec.character = "anna";
  spec.clip = "walk_anna";
  spec.spawn_centre = {-9.0f, 0.0f};
  spec.spawn_size = {4.0f, 4.0f};
  spec.follow = "anna";
  const int none[] = {-1};
  EXPECT_EQ(BakeAgents(*project_, spec, none).message(),
            "crowd bake: agent -1 of 40 does not exist");
  std::vector<int> many(kMaxBaked + 1);
  EXPECT_EQ(BakeAgents(*project_, spec, many).message(), "crowd bake: 33 agents, at most 32");
  EXPECT_EQ(BakeAgents(*project_, spec, {}).message(), "crowd bake: no agents chosen");
  spec.clip = "run";
  const int one[] = {0};
  EXPECT_EQ(BakeAgents(*project_, spec, one).message(), "crowd bake: no clip 'run'");
}

TEST_F(Figure6Crowd, BakedAgentsBecomeCharactersWalkingTheirTrajectory) {
  CrowdSpec spec;
  spec.count = 40;
  spec.character = "anna";
  spec.clip = "walk_anna";
  spec.spawn_centre = {-9.0f, 0.0f};
  spec.spawn_size = {4.0f, 4.0f};
  spec.follow = "anna";
  const int chosen[] = {3, 17};
  BakeOptions options;
  options.seconds = 6.0f;
  auto baked = BakeAgents(*project_, spec, chosen, options);
  ASSERT_TRUE(baked.ok()) << baked.message();
  ASSERT_EQ(baked->names, (std::vector<std::string>{"anna agent 3", "anna agent 17"}));
  ASSERT_EQ(baked->clips.size(), 2u);

  // Where the flock puts the two agents after the same 6 s.
  auto flock = MakeFlock(spec, *project_);
  ASSERT_TRUE(flock.ok());
  const glm::vec2 start[2] = {flock->state().position[3], flock->state().position[17]};
  for (int step = 0; step < 180; ++step) flock->Step(1.0f / 30.0f);
  const glm::vec2 end[2] = {flock->state().position[3], flock->state().position[17]};

  Project p = *project_;
  const size_t characters = p.scene.characters.size(), clips = p.clips.size();
  ASSERT_TRUE(AddBaked(*baked, &p).ok());
  ASSERT_EQ(p.scene.characters.size(), characters + 2);
  ASSERT_EQ(p.clips.size(), clips + 2);
  const Skeleton& skeleton = project_->scene.characters[0].skeleton;
  auto joints = direct::BipedJoints::Find(skeleton, "anna");
  ASSERT_TRUE(joints.ok());
  const std::string roots[2] = {skeleton.dof(joints->root_translation[0]).name,
                                skeleton.dof(joints->root_translation[2]).name};
  for (int k = 0; k < 2; ++k) {
    const Clip& clip = p.clips[clips + static_cast<size_t>(k)];
    EXPECT_EQ(clip.character, baked->names[static_cast<size_t>(k)]);
    // 6 s walked (the path's points are timed) plus the planner's second
    // of standing after the last arrival.
    EXPECT_NEAR(clip.duration, 7.0f, 0.2f);
    // The root starts at the agent's spawn and ends where the agent got to:
    // the walk follows the trajectory, it is not a generic walk forward.
    const int xi = clip.FindChannel(roots[0]), zi = clip.FindChannel(roots[1]);
    ASSERT_TRUE(xi >= 0 && zi >= 0) << roots[0];
    const Channel* x = &clip.channels[static_cast<size_t>(xi)];
    const Channel* z = &clip.channels[static_cast<size_t>(zi)];
    const glm::vec2 first(x->curve.Evaluate(0.0f), z->curve.Evaluate(0.0f));
    const glm::vec2 last(x->curve.Evaluate(clip.duration), z->curve.Evaluate(clip.duration));
    EXPECT_LT(glm::distance(first, start[k]), 0.15f) << k;
    EXPECT_LT(glm::distance(last, end[k]), 0.3f) << k;
    EXPECT_GT(glm::distance(start[k], end[k]), 3.0f) << "the agent walked";
  }
  // Baking the same agents again would reuse the names: refused, unchanged.
  const Project once = p;
  EXPECT_EQ(AddBaked(*baked, &p).message(), "Crowd: bake: the scene already has 'anna agent 3'");
  EXPECT_TRUE(p == once);
}

}  // namespace
}  // namespace kinevo::core::crowd
