#pragma once

// Rendering from the editor, as Blender's Render menu: Render Image (F12,
// the current frame of the current clip), Render Animation... (Ctrl+F12, a
// dialog: clip, frame range, output pattern, format, resolution, camera) and
// View Last Render. A render runs on a core::BackgroundJob through
// RenderClipFrames (ui/offscreen.h, the loop kinevo-cli render uses) with an
// offscreen renderer of its own, on a copy of the project taken when it
// starts, so the animator keeps working and edits cannot race it. Progress
// ("Rendering frame 12 / 60") and Cancel are in the Render window and the
// status bar.
//
// The settings, their validation and the job are plain code below,
// unit-tested in tests/ui/panels/render_dialog_test.cpp; RenderDialog only draws.

#include <atomic>
#include <string>
#include <vector>

#include "core/base/background_job.h"
#include "core/base/status.h"
#include "core/project/project.h"
#include "ui/editor_state.h"
#include "ui/offscreen.h"
#include "ui/panels/file_dialog.h"

namespace kinevo::ui {

// RenderSettings::camera values besides a scene camera's index.
inline constexpr int kViewportCamera = -2;  // the viewport's camera when the render starts
inline constexpr int kFitCamera = -1;       // framed over the range (what kinevo-cli does)

struct RenderSettings {
  int clip = -1;  // index into project.clips
  int first_frame = 0;
  int last_frame = 0;  // inclusive
  // A run of '#' becomes the frame number; the extension picks PNG or EXR.
  // Relative paths are relative to the project's folder.
  std::string output;
  int width = 1280;
  int height = 720;
  int camera = kViewportCamera;  // or kFitCamera, or an index into scene.cameras
};

// "render/<clip>_####.png" with characters that cannot be in a file name
// replaced by '_'.
std::string DefaultRenderPattern(const std::string& clip_name);
// The folder relative output patterns start from: the project file's folder,
// or the working folder for a project never saved.
std::string RenderBaseFolder(const std::string& project_path);
// Settings for `clip`: its whole range, the default pattern, 1280x720, the
// viewport camera.
RenderSettings DefaultRenderSettings(const core::Project& project, int clip);
// "PNG (8-bit sRGB)" / "OpenEXR (half float, linear)" by the extension, ""
// for any other.
std::string RenderFormatName(const std::string& output);
// Replaces the extension of `output` by `extension` (".png" / ".exr").
std::string WithExtension(const std::string& output, const std::string& extension);

// Checks the settings in the dialog's words (clip, empty or out-of-range
// frames, a pattern without '#' for several frames, format, size, an output
// folder that cannot be written or created) and builds the request, the
// output made absolute against `base_folder`. `viewport` is the camera used
// for kViewportCamera. Nothing is created or started.
core::Expected<RenderRequest> BuildRenderRequest(const core::Project& project,
                                                 const RenderSettings& settings,
                                                 const std::string& base_folder,
                                                 const OrbitCamera& viewport);

// One render in the background. Start copies the project, so the caller may
// edit or replace its own at once; the worker reads only the copy.
class RenderJob {
 public:
  RenderJob() = default;
  RenderJob(const RenderJob&) = delete;
  RenderJob& operator=(const RenderJob&) = delete;
  // Cancels a running render and waits for it (the worker reads members).
  ~RenderJob() {
    job_.Cancel();
    job_.Wait();
  }
  // Starts rendering `request` (already validated) of `project`. False,
  // starting nothing, while a render is running.
  bool Start(const core::Project& project, RenderRequest request);
  void Cancel() { job_.Cancel(); }
  bool Running() const { return job_.Running(); }
  // Waits for the worker (tests, shutdown).
  void Wait() { job_.Wait(); }
  // Frames written so far and the range's size; readable while running.
  int FramesDone() const { return done_.load(std::memory_order_acquire); }
  int FrameCount() const { return count_; }
  const RenderRequest& request() const { return request_; }
  // True once, in the first call after the job ended; then status() (the
  // render's error, or Ok) and cancelled() hold the outcome.
  bool TakeFinished();
  const core::Status& status() const { return status_; }
  bool cancelled() const { return cancelled_; }
  // The last file written, "" before the first one. Only after the job
  // ended, or for frames FramesDone() counts (FramePath of the request).
  std::string LastPath() const;

 private:
  core::BackgroundJob job_;
  core::Project project_;  // the copy the worker reads
  RenderRequest request_;
  std::atomic<int> done_{0};
  int count_ = 0;
  core::Status status_;
  bool cancelled_ = false;
  bool reported_ = true;
};

// A rendered image as same-coloured rectangles (runs along a row, merged
// with the identical runs of the rows below), downsampled to at most
// `max_width` columns, for drawing in an ImGui window without a texture
// (ImGui 1.86's Vulkan backend has no API to add one; each rectangle costs
// lavapipe about a microsecond a frame). EXR values are encoded to display
// values first.
struct ImagePreview {
  int width = 0, height = 0;  // of the source image
  int columns = 0, rows = 0;  // of the preview grid
  struct Run {
    uint16_t row, x0, x1;  // x1 exclusive
    uint16_t rows = 1;     // rows row .. row + rows - 1
    uint32_t colour;       // ImGui's packed ABGR
  };
  std::vector<Run> runs;
};
core::Expected<ImagePreview> LoadImagePreview(const std::string& path, int max_width);

class RenderDialog {
 public:
  // The items of the Render menu (inside BeginMenu("Render")).
  void DrawMenu(EditorState& s);
  // Render Image (F12): the current frame of the current clip, with the
  // dialog's size and camera, to the dialog's pattern for that clip.
  void RenderImage(EditorState& s);
  // Render Animation... (Ctrl+F12).
  void OpenDialog(EditorState& s);
  // View Last Render: the Render window with the last image.
  void ViewLastRender(EditorState& s);
  // The Render Animation window and the Render window; polls the job. Once
  // per frame, before any modal popup (see MenuBar::DrawModals).
  void Draw(EditorState& s);
  // The Browse... file dialog; after every other window.
  void DrawModals(EditorState& s);
  // The Browse... dialog is up: global shortcuts stay off.
  bool ModalOpen() const { return browse_.IsOpen(); }
  bool Running() const { return job_.Running(); }

 private:
  void Start(EditorState& s, const RenderSettings& settings);
  void Poll(EditorState& s);
  void DrawSettings(EditorState& s);
  void DrawRenderWindow(EditorState& s);
  void DrawProgress(EditorState& s);
  // Loads the preview of `path`; `reload` re-reads a file shown already (a
  // render wrote it again).
  void ShowImage(EditorState& s, const std::string& path, bool reload);

  RenderJob job_;
  RenderSettings settings_;
  std::string settings_project_;  // the project path the settings belong to
  bool settings_edited_pattern_ = false;
  bool dialog_open_ = false;
  bool focus_dialog_ = false;
  bool window_open_ = false;
  std::string error_;  // the last validation error, shown in the dialog
  char output_[1024] = {};
  FileDialog browse_;
  std::string last_path_;  // the last image written by a render
  std::string preview_path_;
  ImagePreview preview_;
  std::string preview_error_;
  // The progress line last put in the status bar; a newer message (an edit's
  // log line) is left alone.
  std::string status_line_;
  double started_ = 0.0;       // ImGui::GetTime() when the render started
  double preview_time_ = 0.0;  // when the preview was last loaded during a render
  // How the last render ended; names the Render window's image anchor
  // (render:finished / render:cancelled / render:failed).
  std::string outcome_ = "finished";
};

}  // namespace kinevo::ui
