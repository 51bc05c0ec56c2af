// Headless rendering (ui/offscreen.h): the editor's Vulkan renderer with no
// window, surface or display draws the demo's jump into PNG and EXR files;
// the automatic camera keeps the whole jump in frame.
#include "ui/offscreen.h"

#include <unistd.h>  // getpid: one temp folder per test process

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "core/project/project_io.h"

namespace kinevo::ui {
namespace {

namespace fs = std::filesystem;

// The viewport backdrop, kViewportClear in ui/renderer.cpp, as 8-bit.
constexpr int kBackground[3] = {51, 52, 56};

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Headless means headless: no display may be used.
    unsetenv("DISPLAY");
    unsetenv("WAYLAND_DISPLAY");
    dir_ = fs::temp_directory_path() / ("kinevo_render_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    auto loaded = core::LoadProject(std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo");
    ASSERT_TRUE(loaded.ok()) << loaded.message();
    project_ = std::move(loaded).value();
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  core::Project project_;
};

struct Image {
  int width = 0, height = 0, channels = 0;
  OIIO::TypeDesc format;
  std::vector<float> pixels;
  const float* at(int x, int y) const {
    return &pixels[(static_cast<size_t>(y) * width + x) * channels];
  }
};

Image Read(const fs::path& path) {
  Image im;
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) {
    ADD_FAILURE() << "cannot open " << path << ": " << OIIO::geterror();
    return im;
  }
  const OIIO::ImageSpec& spec = in->spec();
  im.width = spec.width;
  im.height = spec.height;
  im.channels = spec.nchannels;
  im.format = spec.format;
  im.pixels.resize(static_cast<size_t>(im.width) * im.height * im.channels);
  EXPECT_TRUE(in->read_image(0, 0, 0, im.channels, OIIO::TypeDesc::FLOAT, im.pixels.data()));
  in->close();
  return im;
}

bool IsBackground(const float* p) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(p[k] * 255.0f - kBackground[k]) > 4.0f) return false;
  }
  return true;
}

// The lit figure: bright and nearly grey (the grid never gets this bright;
// its red axis is not grey).
bool IsFigure(const float* p) {
  const float lo = std::min({p[0], p[1], p[2]}), hi = std::max({p[0], p[1], p[2]});
  return lo * 255.0f > 110.0f && (hi - lo) * 255.0f < 70.0f;
}

TEST(FramePath, PadsTheRunOfHashes) {
  EXPECT_EQ(FramePath("out/frame_####.png", 7), "out/frame_0007.png");
  EXPECT_EQ(FramePath("f#.exr", 12), "f12.exr");
  EXPECT_EQ(FramePath("a_##_b.png", 123), "a_123_b.png");
  EXPECT_EQ(FramePath("still.png", 3), "still.png");
}

TEST(FrameBounds, EveryCornerOfTheBoxIsInViewWithTheMargin) {
  const glm::vec3 lo(-0.4f, 0.0f, -0.3f), hi(0.5f, 2.3f, 0.6f);
  for (float aspect : {16.0f / 9.0f, 1.0f, 0.5f}) {
    OrbitCamera cam = FrameBounds(lo, hi, aspect, OrbitCamera{}, 0.1f);
    EXPECT_NEAR(cam.target.y, 1.15f, 1e-5f);
    EXPECT_FLOAT_EQ(cam.yaw, OrbitCamera{}.yaw);
    const glm::mat4 vp = cam.Projection(aspect) * cam.View();
    float extreme = 0.0f;  // the largest |ndc| coordinate of any corner
    for (int i = 0; i < 8; ++i) {
      glm::vec3 p((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
      glm::vec4 clip = vp * glm::vec4(p, 1.0f);
      ASSERT_GT(clip.w, 0.0f);
      extreme = std::max({extreme, std::abs(clip.x / clip.w), std::abs(clip.y / clip.w)});
    }
    // Inside the 90% box, and touching it: the fit is tight, not just safe.
    EXPECT_LE(extreme, 0.9f + 1e-4f) << "aspect " << aspect;
    EXPECT_GE(extreme, 0.9f - 1e-3f) << "aspect " << aspect;
  }
  OrbitCamera base;
  base.distance = 7.0f;
  EXPECT_FLOAT_EQ(FrameBounds(glm::vec3(1.0f), glm::vec3(0.0f), 1.0f, base).distance, 7.0f);
}

TEST_F(RenderTest, AutomaticCameraKeepsTheWholeJumpInFrame) {
  const core::Clip& jump = project_.clips[project_.FindClip("jump")];
  glm::vec3 lo, hi;
  ClipBounds(project_, jump, 0, jump.FrameCount() - 1, &lo, &hi);
  // The apex lifts the head and raised hands well above standing height.
  EXPECT_GT(hi.y, 2.0f);
  EXPECT_NEAR(lo.y, 0.0f, 0.1f);
  const float aspect = 16.0f / 9.0f;
  const OrbitCamera cam = FrameBounds(lo, hi, aspect, OrbitCamera{});
  const glm::mat4 vp = cam.Projection(aspect) * cam.View();
  const core::Character& hero =
      project_.scene.characters[project_.scene.FindCharacter(jump.character)];
  const glm::mat4 base = project_.scene.WorldMatrices()[hero.node];
  for (int f = 0; f < jump.FrameCount(); ++f) {
    const auto poses = PosesAt(project_, jump, std::min(f / jump.frame_rate, jump.duration));
    const int c = project_.scene.FindCharacter(jump.character);
    for (const glm::mat4& g : hero.skeleton.Forward(poses[c])) {
      glm::vec2 px;
      ASSERT_TRUE(ProjectToViewport(vp, glm::vec3(base * g[3]), {0, 0}, {1280, 720}, &px));
      EXPECT_GT(px.y, 0.02f * 720) << "frame " << f << " leaves the top of the frame";
      EXPECT_LT(px.y, 0.98f * 720) << "frame " << f;
      EXPECT_GT(px.x, 0.0f) << "frame " << f;
      EXPECT_LT(px.x, 1280.0f) << "frame " << f;
    }
  }
}

TEST_F(RenderTest, ThreeJumpFramesToPngHeadless) {
  RenderRequest request;
  request.clip = "jump";
  request.first_frame = 22;  // around the apex (0.76 s at 30 fps)
  request.last_frame = 24;
  request.output = (dir_ / "seq" / "frame_####.png").string();  // the folder is created
  std::vector<std::string> written;
  core::Status s = RenderClipFrames(project_, request,
                                    [&](int, const std::string& path) { written.push_back(path); });
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(written.size(), 3u);
  EXPECT_EQ(written[0], (dir_ / "seq" / "frame_0022.png").string());
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "seq"))
    files += e.path().extension() == ".png";
  EXPECT_EQ(files, 3);

  std::vector<float> previous;
  for (const std::string& path : written) {
    Image im = Read(path);
    ASSERT_EQ(im.width, 1280);
    ASSERT_EQ(im.height, 720);
    ASSERT_EQ(im.channels, 3);
    EXPECT_EQ(im.format, OIIO::TypeDesc::UINT8);
    int figure = 0, top = im.height;
    for (int y = 0; y < im.height; ++y) {
      for (int x = 0; x < im.width; ++x) {
        if (IsFigure(im.at(x, y))) {
          ++figure;
          top = std::min(top, y);
        }
      }
    }
    EXPECT_GT(figure, 3000) << path << ": the figure is missing";
    EXPECT_GT(top, 10) << path << ": the figure reaches the top border";
    for (int y = 0; y < 4; ++y) {
      for (int x = 0; x < im.width; ++x) {
        ASSERT_TRUE(IsBackground(im.at(x, y)))
            << path << ": pixel (" << x << ", " << y << ") on the top border is not background";
      }
    }
    EXPECT_NE(im.pixels, previous) << path << ": the animation does not move";
    previous = im.pixels;
  }
}

TEST_F(RenderTest, ExrIsHalfFloatLinear) {
  RenderRequest request;
  request.clip = "jump";
  request.first_frame = request.last_frame = 23;
  request.width = 320;
  request.height = 180;
  request.output = (dir_ / "apex.exr").string();
  core::Status s = RenderClipFrames(project_, request);
  ASSERT_TRUE(s.ok()) << s.message();
  request.output = (dir_ / "apex.png").string();
  s = RenderClipFrames(project_, request);
  ASSERT_TRUE(s.ok()) << s.message();
  Image exr = Read(dir_ / "apex.exr");
  Image png = Read(dir_ / "apex.png");
  ASSERT_EQ(exr.width, 320);
  ASSERT_EQ(exr.height, 180);
  ASSERT_EQ(exr.channels, 3);
  EXPECT_EQ(exr.format, OIIO::TypeDesc::HALF);
  // The corner is background: 0.2 display-referred is 0.0331 in linear light.
  EXPECT_NEAR(exr.at(0, 0)[0], LinearFromDisplay(0.2f), 1e-3f);
  EXPECT_NEAR(exr.at(0, 0)[0], 0.0331f, 1e-3f);
  // Everywhere, EXR is the PNG's value linearised (within 8-bit rounding).
  double worst = 0.0;
  for (int y = 0; y < exr.height; ++y) {
    for (int x = 0; x < exr.width; ++x) {
      for (int k = 0; k < 3; ++k) {
        const float lin = LinearFromDisplay(png.at(x, y)[k]);
        worst = std::max(worst, static_cast<double>(std::abs(exr.at(x, y)[k] - lin)));
      }
    }
  }
  EXPECT_LT(worst, 0.01);
}

TEST_F(RenderTest, ErrorsNameTheBadArgument) {
  RenderRequest request;
  request.clip = "jump";
  request.first_frame = 0;
  request.last_frame = 2;
  request.output = (dir_ / "f_####.png").string();
  EXPECT_TRUE(ValidateRenderRequest(project_, request).ok());

  RenderRequest bad = request;
  bad.clip = "moonwalk";
  core::Status s = ValidateRenderRequest(project_, bad);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no clip 'moonwalk'"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("jump"), std::string::npos) << s.message();  // lists the clips

  bad = request;
  bad.first_frame = 5;
  bad.last_frame = 500;
  s = ValidateRenderRequest(project_, bad);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--frames 5-500"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("0-39"), std::string::npos) << s.message();

  bad = request;
  bad.output = (dir_ / "f_####.jpg").string();
  s = ValidateRenderRequest(project_, bad);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(".png or .exr"), std::string::npos) << s.message();

  bad = request;
  bad.output = (dir_ / "f.png").string();  // three frames, one name
  EXPECT_FALSE(ValidateRenderRequest(project_, bad).ok());

  bad = request;
  bad.camera = "crane";
  s = ValidateRenderRequest(project_, bad);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no camera 'crane'"), std::string::npos) << s.message();

  // An output folder under a regular file cannot exist (even for root).
  fs::create_directories(dir_);
  std::ofstream(dir_ / "plain_file") << "x";
  bad = request;
  bad.output = (dir_ / "plain_file" / "f_####.png").string();
  s = RenderClipFrames(project_, bad);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find((dir_ / "plain_file").string()), std::string::npos) << s.message();
}

TEST_F(RenderTest, SceneCameraRendersFromTheCamera) {
  RenderRequest request;
  request.clip = "jump";
  request.first_frame = request.last_frame = 0;
  request.width = 320;
  request.height = 180;
  request.camera = "camera";
  request.output = (dir_ / "cam.png").string();
  core::Status s = RenderClipFrames(project_, request);
  ASSERT_TRUE(s.ok()) << s.message();
  request.camera.clear();
  request.output = (dir_ / "auto.png").string();
  s = RenderClipFrames(project_, request);
  ASSERT_TRUE(s.ok()) << s.message();
  Image cam = Read(dir_ / "cam.png"), automatic = Read(dir_ / "auto.png");
  int figure = 0;
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) figure += IsFigure(cam.at(x, y));
  }
  EXPECT_GT(figure, 50);
  EXPECT_NE(cam.pixels, automatic.pixels);
}

}  // namespace
}  // namespace kinevo::ui
