// Test helper for the interop stage: writes Kinevo's own forward kinematics
// of every clip of a project (every joint's world position at every frame,
// the character's scene placement applied) as JSON, the reference that the
// Blender and three.js checks compare their evaluation of the export with.
// usage: interop_fk PROJECT OUT_JSON
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/clip/clip.h"
#include "core/project/project_io.h"

int main(int argc, char** argv) {
  using namespace kinevo;
  if (argc != 3) {
    std::fprintf(stderr, "usage: interop_fk PROJECT OUT_JSON\n");
    return 2;
  }
  auto project = core::LoadProject(argv[1]);
  if (!project.ok()) {
    std::fprintf(stderr, "%s\n", project.message().c_str());
    return 1;
  }
  const core::Scene& scene = project->scene;
  const std::vector<glm::mat4> world = scene.WorldMatrices();
  nlohmann::json out;
  out["characters"] = nlohmann::json::object();
  for (const core::Character& c : scene.characters) {
    nlohmann::json joints = nlohmann::json::array();
    for (int j = 0; j < c.skeleton.JointCount(); ++j) joints.push_back(c.skeleton.joint(j).name);
    const glm::vec3 p(world[c.node][3]);
    out["characters"][c.name] = {{"joints", joints}, {"position", {p.x, p.y, p.z}}};
  }
  out["clips"] = nlohmann::json::array();
  for (const core::Clip& clip : project->clips) {
    const int ci = scene.FindCharacter(clip.character);
    if (ci < 0) continue;
    const core::Character& c = scene.characters[ci];
    const std::vector<int> dof_channel = core::ResolveDofChannels(clip, c.skeleton);
    std::vector<float> pose(c.skeleton.DofCount());
    nlohmann::json frames = nlohmann::json::array();
    nlohmann::json times = nlohmann::json::array();
    for (int f = 0; f < clip.FrameCount(); ++f) {
      const float t =
          std::min(static_cast<float>(f / static_cast<double>(clip.frame_rate)), clip.duration);
      core::SamplePose(clip, dof_channel, c.skeleton, t, pose);
      const std::vector<glm::mat4> global = c.skeleton.Forward(pose);
      nlohmann::json frame = nlohmann::json::array();
      for (const glm::mat4& g : global) {
        const glm::vec3 w(world[c.node] * g[3]);
        frame.push_back({w.x, w.y, w.z});
      }
      times.push_back(t);
      frames.push_back(std::move(frame));
    }
    out["clips"].push_back({{"name", clip.name},
                            {"character", clip.character},
                            {"frame_rate", clip.frame_rate},
                            {"duration", clip.duration},
                            {"times", std::move(times)},
                            {"positions", std::move(frames)}});
  }
  std::ofstream(argv[2]) << out.dump();
  return 0;
}
