// The editor's Render menu (ui/panels/render_dialog.h): the dialog's
// defaults and validation, and the render job that shares RenderClipFrames
// with kinevo-cli render: frames written from a copy of the project, the
// stop flag, and the preview drawn without a texture.
#include "ui/panels/render_dialog.h"

#include <unistd.h>  // getpid: one temp folder per test process

#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "core/project/project_io.h"
#include "ui/script/ui_script.h"

namespace kinevo::ui {
namespace {

namespace fs = std::filesystem;

class RenderDialogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // The job renders headless, as kinevo-cli does.
    unsetenv("DISPLAY");
    unsetenv("WAYLAND_DISPLAY");
    dir_ = fs::temp_directory_path() / ("kinevo_render_dialog_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    auto loaded = core::LoadProject(std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo");
    ASSERT_TRUE(loaded.ok()) << loaded.message();
    project_ = std::move(loaded).value();
    jump_ = project_.FindClip("jump");
    ASSERT_GE(jump_, 0);
  }
  void TearDown() override { fs::remove_all(dir_); }

  RenderSettings Jump(int first, int last, const std::string& output) const {
    RenderSettings s = DefaultRenderSettings(project_, jump_);
    s.first_frame = first;
    s.last_frame = last;
    s.output = output;
    return s;
  }
  core::Expected<RenderRequest> Build(const RenderSettings& s) const {
    return BuildRenderRequest(project_, s, dir_.string(), OrbitCamera{});
  }

  fs::path dir_;
  core::Project project_;
  int jump_ = -1;
};

size_t CountFiles(const fs::path& dir) {
  size_t n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) n += e.is_regular_file();
  return n;
}

TEST_F(RenderDialogTest, DefaultsAreTheClipsRangeBesideTheProject) {
  const RenderSettings s = DefaultRenderSettings(project_, jump_);
  EXPECT_EQ(s.clip, jump_);
  EXPECT_EQ(s.first_frame, 0);
  EXPECT_EQ(s.last_frame, project_.clips[jump_].FrameCount() - 1);
  EXPECT_EQ(s.last_frame, 39);
  EXPECT_EQ(s.output, "render/jump_####.png");
  EXPECT_EQ(s.width, 1280);
  EXPECT_EQ(s.height, 720);
  EXPECT_EQ(s.camera, kViewportCamera);
  EXPECT_EQ(DefaultRenderPattern("a/b#c"), "render/a_b_c_####.png");
  EXPECT_EQ(RenderBaseFolder("/projects/walks/demo.kinevo"), "/projects/walks");

  // Relative patterns start at the project's folder.
  auto request = Build(s);
  ASSERT_TRUE(request.ok()) << request.message();
  EXPECT_EQ(request->output, (dir_ / "render" / "jump_####.png").string());
  EXPECT_EQ(request->clip, "jump");
  EXPECT_EQ(request->last_frame, 39);
  ASSERT_TRUE(request->view_camera.has_value());
  EXPECT_FALSE(fs::exists(dir_ / "render")) << "validation must not create the folder";
}

TEST_F(RenderDialogTest, FormatFollowsTheExtension) {
  EXPECT_EQ(RenderFormatName("a/walk_####.png"), "PNG (8-bit sRGB)");
  EXPECT_EQ(RenderFormatName("a/walk_####.EXR"), "OpenEXR (half float, linear)");
  EXPECT_EQ(RenderFormatName("a/walk_####.tif"), "");
  EXPECT_EQ(WithExtension("render/walk_####.png", ".exr"), "render/walk_####.exr");
  EXPECT_EQ(WithExtension("render/walk_####", ".png"), "render/walk_####.png");
}

TEST_F(RenderDialogTest, ValidationNamesTheFieldAndStartsNothing) {
  // Empty range.
  auto r = Build(Jump(12, 5, "out/jump_####.png"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("Frames 12-5: the range is empty"), std::string::npos) << r.message();
  // Past the clip's end.
  r = Build(Jump(0, 40, "out/jump_####.png"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("has frames 0-39"), std::string::npos) << r.message();
  // Several frames, one name.
  r = Build(Jump(0, 2, "out/jump.png"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("3 frames need #### in the name"), std::string::npos) << r.message();
  // ... but one frame may have a plain name.
  EXPECT_TRUE(Build(Jump(4, 4, "out/jump.png")).ok());
  // Not PNG or EXR.
  r = Build(Jump(0, 2, "out/jump_####.jpg"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("must end in .png or .exr"), std::string::npos) << r.message();
  // Resolution.
  RenderSettings tiny = Jump(0, 0, "out/t.png");
  tiny.width = 8;
  r = Build(tiny);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("Resolution 8 x 720"), std::string::npos) << r.message();
  // An output folder that cannot be created: under a regular file (fails
  // even for root, who may write anywhere else).
  std::ofstream(dir_ / "plain_file") << "x";
  r = Build(Jump(0, 2, "plain_file/sub/jump_####.png"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message().rfind("Output: ", 0), 0u) << r.message();
  EXPECT_NE(r.message().find("is not a folder"), std::string::npos) << r.message();
  EXPECT_NE(r.message().find((dir_ / "plain_file").string()), std::string::npos) << r.message();
  // No clip chosen.
  RenderSettings none = Jump(0, 2, "out/x_####.png");
  none.clip = -1;
  EXPECT_FALSE(Build(none).ok());
  // A scene camera by index; one past the end is refused.
  RenderSettings cam = Jump(0, 0, "out/c.png");
  ASSERT_FALSE(project_.scene.cameras.empty());
  cam.camera = 0;
  auto with_camera = Build(cam);
  ASSERT_TRUE(with_camera.ok()) << with_camera.message();
  EXPECT_EQ(with_camera->camera, project_.scene.cameras[0].name);
  EXPECT_FALSE(with_camera->view_camera.has_value());
  cam.camera = static_cast<int>(project_.scene.cameras.size());
  EXPECT_FALSE(Build(cam).ok());
  // Nothing above created a file or folder.
  EXPECT_EQ(CountFiles(dir_), 1u);
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(RenderDialogTest, StopFlagEndsTheSharedLoopBetweenFrames) {
  RenderRequest request;
  request.clip = "jump";
  request.first_frame = 10;
  request.last_frame = 19;
  request.width = 160;
  request.height = 90;
  request.output = (dir_ / "stop" / "f_####.png").string();
  std::atomic<bool> stop{true};
  int frames = 0;
  core::Status s = RenderClipFrames(
      project_, request, [&](int, const std::string&) { ++frames; }, &stop);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(frames, 0);
  EXPECT_FALSE(fs::exists(dir_ / "stop")) << "a cancelled render creates nothing";

  // Stopped after the second file: exactly two frames, the first two.
  stop = false;
  std::vector<int> written;
  s = RenderClipFrames(
      project_, request,
      [&](int frame, const std::string&) {
        written.push_back(frame);
        if (written.size() == 2) stop = true;
      },
      &stop);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(written, (std::vector<int>{10, 11}));
  EXPECT_EQ(CountFiles(dir_ / "stop"), 2u);
  EXPECT_TRUE(fs::exists(dir_ / "stop" / "f_0011.png"));
}

TEST_F(RenderDialogTest, JobRendersACopyOfTheProject) {
  RenderSettings settings = Jump(22, 24, "job/jump_####.png");
  settings.camera = kFitCamera;
  settings.width = 320;
  settings.height = 180;
  auto request = Build(settings);
  ASSERT_TRUE(request.ok()) << request.message();
  RenderJob job;
  EXPECT_FALSE(job.TakeFinished()) << "nothing started yet";
  ASSERT_TRUE(job.Start(project_, *request));
  EXPECT_FALSE(job.Start(project_, *request)) << "one render at a time";
  // The editor may edit (here: empty) its project at once: the job has a copy.
  project_.clips.clear();
  project_.scene.characters.clear();
  job.Wait();
  ASSERT_TRUE(job.TakeFinished());
  EXPECT_FALSE(job.TakeFinished()) << "the end is reported once";
  ASSERT_TRUE(job.status().ok()) << job.status().message();
  EXPECT_FALSE(job.cancelled());
  EXPECT_EQ(job.FrameCount(), 3);
  EXPECT_EQ(job.FramesDone(), 3);
  EXPECT_EQ(job.LastPath(), (dir_ / "job" / "jump_0024.png").string());
  for (const char* f : {"jump_0022.png", "jump_0023.png", "jump_0024.png"}) {
    EXPECT_TRUE(fs::exists(dir_ / "job" / f)) << f;
  }
  EXPECT_EQ(CountFiles(dir_ / "job"), 3u);

  // The preview of the last frame: the image's size, fewer runs than pixels
  // (flat areas merge), the backdrop in the corner and more than a backdrop.
  auto preview = LoadImagePreview(job.LastPath(), 160);
  ASSERT_TRUE(preview.ok()) << preview.message();
  EXPECT_EQ(preview->width, 320);
  EXPECT_EQ(preview->height, 180);
  EXPECT_EQ(preview->columns, 160);
  EXPECT_EQ(preview->rows, 90);
  EXPECT_LT(preview->runs.size(), 160u * 90u / 2);
  std::vector<int> covered(preview->rows, 0);
  std::set<uint32_t> colours;
  for (const ImagePreview::Run& run : preview->runs) {
    ASSERT_LT(run.x0, run.x1);
    ASSERT_GE(run.rows, 1);
    ASSERT_LE(run.row + run.rows, preview->rows);
    for (int row = run.row; row < run.row + run.rows; ++row) covered[row] += run.x1 - run.x0;
    colours.insert(run.colour);
  }
  for (int row = 0; row < preview->rows; ++row) ASSERT_EQ(covered[row], 160) << row;
  EXPECT_GT(colours.size(), 8u);
  // Row 0 starts with the viewport backdrop (51, 52, 56), quantised to 5 bits.
  const uint32_t corner = preview->runs.front().colour;
  EXPECT_NEAR(static_cast<int>(corner & 0xff), 51, 4);
  EXPECT_NEAR(static_cast<int>((corner >> 8) & 0xff), 52, 4);
  EXPECT_NEAR(static_cast<int>((corner >> 16) & 0xff), 56, 4);
}

TEST_F(RenderDialogTest, CancelledJobKeepsTheFramesWritten) {
  RenderSettings settings = Jump(0, 39, "cancel/jump_####.exr");
  settings.width = 64;
  settings.height = 36;
  auto request = Build(settings);
  ASSERT_TRUE(request.ok()) << request.message();
  RenderJob job;
  ASSERT_TRUE(job.Start(project_, *request));
  job.Cancel();
  job.Wait();
  ASSERT_TRUE(job.TakeFinished());
  ASSERT_TRUE(job.status().ok()) << job.status().message();
  // Where the worker saw the flag depends on the scheduler; what it wrote
  // matches what it reports either way.
  EXPECT_EQ(job.cancelled(), job.FramesDone() < 40);
  EXPECT_EQ(CountFiles(dir_ / "cancel"), static_cast<size_t>(job.FramesDone()));
}

TEST_F(RenderDialogTest, ExrPreviewShowsDisplayValues) {
  RenderSettings settings = Jump(23, 23, "exr/apex.exr");
  settings.camera = kFitCamera;
  settings.width = 160;
  settings.height = 90;
  auto request = Build(settings);
  ASSERT_TRUE(request.ok()) << request.message();
  ASSERT_TRUE(RenderClipFrames(project_, *request).ok());
  // The file holds linear light (the backdrop's 51/255 is about 0.033), the
  // preview the display values the viewport shows.
  auto preview = LoadImagePreview((dir_ / "exr" / "apex.exr").string(), 160);
  ASSERT_TRUE(preview.ok()) << preview.message();
  const uint32_t corner = preview->runs.front().colour;
  EXPECT_NEAR(static_cast<int>(corner & 0xff), 51, 5);
  EXPECT_NEAR(static_cast<int>((corner >> 16) & 0xff), 56, 5);
}

TEST_F(RenderDialogTest, PreviewOfAMissingFileIsAnError) {
  auto preview = LoadImagePreview((dir_ / "gone.png").string(), 100);
  ASSERT_FALSE(preview.ok());
  EXPECT_NE(preview.message().find("gone.png"), std::string::npos) << preview.message();
}

// The render session waits for the job with `wait_anchor`: frames pass
// until the anchor appears, and a job that never ends fails the script.
TEST(UiScriptWaitAnchor, WaitsForTheAnchorThenGoesOn) {
  EditorState s;
  UiScript script;
  std::string shot;
  ASSERT_TRUE(script.RunLine(s, "wait_anchor render:finished 600", &shot).ok());
  EXPECT_FALSE(script.Done());
  for (int frame = 0; frame < 3; ++frame) {
    ASSERT_TRUE(script.Step(s, &shot).ok());
    EXPECT_FALSE(script.Done()) << "still waiting";
  }
  s.anchors["render:finished"] = glm::vec2(10, 10);
  ASSERT_TRUE(script.Step(s, &shot).ok());
  EXPECT_TRUE(script.Done());
}

TEST(UiScriptWaitAnchor, FailsAtTheDeadlineNamingNearAnchors) {
  EditorState s;
  s.anchors["render:failed"] = glm::vec2(10, 10);
  UiScript script;
  std::string shot;
  ASSERT_TRUE(script.RunLine(s, "wait_anchor @render:finished 0.001", &shot).ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // past the deadline
  core::Status st = script.Step(s, &shot);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("still waiting after 0.001 s"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("render:failed"), std::string::npos) << st.message();
  EXPECT_TRUE(script.Done());

  EXPECT_FALSE(script.RunLine(s, "wait_anchor render:finished", &shot).ok());
  EXPECT_FALSE(script.RunLine(s, "wait_anchor render:finished 0", &shot).ok());
  EXPECT_FALSE(script.RunLine(s, "use_image /nonexistent/frame.png", &shot).ok());
}

}  // namespace
}  // namespace kinevo::ui
