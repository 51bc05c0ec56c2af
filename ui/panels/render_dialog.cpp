#include "ui/panels/render_dialog.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <tuple>

#include <OpenImageIO/imageio.h>

#include "imgui.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {
namespace {

namespace fs = std::filesystem;

std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::string Extension(const std::string& path) {
  return Lower(fs::path(path).extension().string());
}

std::string CameraLabel(const core::Project& project, int camera) {
  if (camera == kViewportCamera) return "Viewport camera";
  if (camera == kFitCamera) return "Fit over the range";
  if (camera >= 0 && camera < static_cast<int>(project.scene.cameras.size())) {
    return "Scene camera '" + project.scene.cameras[camera].name + "'";
  }
  return "(missing camera)";
}

// An encoded display value (what PNG stores) from a linear one (EXR).
float DisplayFromLinear(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

// A label on the left, the widget filling the rest of the row.
void Label(const char* text) {
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted(text);
  ImGui::SameLine(96.0f);
}

ImVec4 ErrorColour() {
  return ImVec4(1.0f, 0.55f, 0.5f, 1.0f);
}

constexpr float kDialogWidth = 470.0f;

// The Render window's image grid: about the window's default width, so
// each run is about a pixel tall (1.5 to 2.5 thousand rectangles).
constexpr int kPreviewColumns = 256;

}  // namespace

// ---- settings and validation -----------------------------------------------------

std::string DefaultRenderPattern(const std::string& clip_name) {
  std::string name = clip_name.empty() ? std::string("render") : clip_name;
  for (char& c : name) {
    if (c == '/' || c == '\\' || c == '#' || c == ':' ||
        std::iscntrl(static_cast<unsigned char>(c)))
      c = '_';
  }
  return "render/" + name + "_####.png";
}

std::string RenderBaseFolder(const std::string& project_path) {
  std::error_code ec;
  if (!project_path.empty()) {
    const fs::path dir = fs::absolute(project_path, ec).parent_path();
    if (!ec) return dir.string();
  }
  return fs::current_path(ec).string();
}

RenderSettings DefaultRenderSettings(const core::Project& project, int clip) {
  RenderSettings s;
  if (clip < 0 || clip >= static_cast<int>(project.clips.size())) clip = -1;
  s.clip = clip;
  if (clip >= 0) {
    s.last_frame = std::max(0, project.clips[clip].FrameCount() - 1);
    s.output = DefaultRenderPattern(project.clips[clip].name);
  } else {
    s.output = DefaultRenderPattern("");
  }
  return s;
}

std::string RenderFormatName(const std::string& output) {
  const std::string ext = Extension(output);
  if (ext == ".png") return "PNG (8-bit sRGB)";
  if (ext == ".exr") return "OpenEXR (half float, linear)";
  return "";
}

std::string WithExtension(const std::string& output, const std::string& extension) {
  fs::path p(output);
  if (p.filename().empty()) return output + "frame_####" + extension;
  p.replace_extension(extension);
  return p.string();
}

core::Expected<RenderRequest> BuildRenderRequest(const core::Project& project,
                                                 const RenderSettings& settings,
                                                 const std::string& base_folder,
                                                 const OrbitCamera& viewport) {
  using core::Status;
  if (settings.clip < 0 || settings.clip >= static_cast<int>(project.clips.size())) {
    return Status::Error(project.clips.empty() ? "Clip: the project has no clip to render"
                                               : "Clip: choose the clip to render");
  }
  const core::Clip& clip = project.clips[settings.clip];
  const int last = std::max(0, clip.FrameCount() - 1);
  const std::string range =
      std::to_string(settings.first_frame) + "-" + std::to_string(settings.last_frame);
  if (settings.last_frame < settings.first_frame) {
    return Status::Error("Frames " + range + ": the range is empty (the start is after the end)");
  }
  if (settings.first_frame < 0 || settings.last_frame > last) {
    return Status::Error("Frames " + range + ": clip '" + clip.name + "' has frames 0-" +
                         std::to_string(last));
  }
  if (settings.output.empty()) {
    return Status::Error("Output: type a file name such as render/" + clip.name + "_####.png");
  }
  if (RenderFormatName(settings.output).empty()) {
    return Status::Error("Output " + settings.output + ": the file must end in .png or .exr");
  }
  if (settings.output.find('#') == std::string::npos &&
      settings.last_frame > settings.first_frame) {
    const fs::path named(settings.output);
    const std::string example =
        (named.parent_path() / (named.stem().string() + "_####" + named.extension().string()))
            .string();
    return Status::Error("Output " + settings.output + ": " +
                         std::to_string(settings.last_frame - settings.first_frame + 1) +
                         " frames need #### in the name for the frame number (e.g. " + example +
                         ")");
  }
  if (settings.width < 16 || settings.height < 16 || settings.width > 16384 ||
      settings.height > 16384) {
    return Status::Error("Resolution " + std::to_string(settings.width) + " x " +
                         std::to_string(settings.height) + ": each side must be 16 to 16384");
  }
  RenderRequest request;
  request.clip = clip.name;
  request.first_frame = settings.first_frame;
  request.last_frame = settings.last_frame;
  fs::path out(settings.output);
  if (out.is_relative()) out = fs::path(base_folder) / out;
  request.output = out.lexically_normal().string();
  request.width = settings.width;
  request.height = settings.height;
  if (settings.camera == kViewportCamera) {
    request.view_camera = viewport;
  } else if (settings.camera >= 0) {
    if (settings.camera >= static_cast<int>(project.scene.cameras.size())) {
      return Status::Error("Camera: the scene camera is gone; choose another");
    }
    request.camera = project.scene.cameras[settings.camera].name;
  }
  if (Status s = ValidateRenderRequest(project, request); !s) {
    // The remaining checks (the output folder, the character) in the
    // dialog's words: drop the CLI's "-o PATH: " prefix.
    std::string message = s.message();
    const std::string prefix = "-o " + request.output + ": ";
    if (message.rfind(prefix, 0) == 0) message = "Output: " + message.substr(prefix.size());
    return Status::Error(message);
  }
  return request;
}

// ---- RenderJob --------------------------------------------------------------------

bool RenderJob::Start(const core::Project& project, RenderRequest request) {
  if (job_.Running()) return false;
  job_.Wait();  // the previous worker, if any, is gone before its inputs change
  project_ = project;
  request_ = std::move(request);
  count_ = request_.last_frame - request_.first_frame + 1;
  done_.store(0, std::memory_order_relaxed);
  status_ = core::Status::Ok();
  cancelled_ = false;
  reported_ = false;
  return job_.Start([this](const std::atomic<bool>& stop) {
    core::Status s = RenderClipFrames(
        project_, request_,
        [this](int, const std::string&) { done_.fetch_add(1, std::memory_order_release); }, &stop);
    cancelled_ = s.ok() && stop.load() && done_.load() < count_;
    status_ = std::move(s);
  });
}

bool RenderJob::TakeFinished() {
  if (reported_ || !job_.Finished()) return false;
  reported_ = true;
  return true;
}

std::string RenderJob::LastPath() const {
  const int done = FramesDone();
  return done == 0 ? std::string() : FramePath(request_.output, request_.first_frame + done - 1);
}

// ---- preview ------------------------------------------------------------------------

core::Expected<ImagePreview> LoadImagePreview(const std::string& path, int max_width) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) return core::Status::Error("cannot read '" + path + "': " + OIIO::geterror());
  const OIIO::ImageSpec spec = in->spec();
  const int channels = spec.nchannels;
  if (spec.width < 1 || spec.height < 1 || channels < 3) {
    return core::Status::Error("'" + path + "' is not an RGB image");
  }
  std::vector<float> px(static_cast<size_t>(spec.width) * spec.height * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, px.data())) {
    return core::Status::Error("cannot read the pixels of '" + path + "': " + in->geterror());
  }
  in->close();
  const bool linear = Extension(path) == ".exr";
  ImagePreview p;
  p.width = spec.width;
  p.height = spec.height;
  p.columns = std::clamp(max_width, 1, spec.width);
  p.rows = std::max(
      1, static_cast<int>(std::lround(static_cast<double>(spec.height) * p.columns / spec.width)));
  // Runs that ended on the previous row, by (x0, x1, colour): index in runs.
  std::map<std::tuple<int, int, uint32_t>, size_t> open, next_open;
  constexpr float kTol = 0.045f;  // about 11 of 255 a channel
  std::vector<float> row(static_cast<size_t>(p.columns) * 3);
  for (int r = 0; r < p.rows; ++r) {
    open.swap(next_open);
    next_open.clear();
    const int y0 = r * spec.height / p.rows, y1 = std::max(y0 + 1, (r + 1) * spec.height / p.rows);
    // The average of each cell's source block, in display values.
    for (int c = 0; c < p.columns; ++c) {
      const int x0 = c * spec.width / p.columns,
                x1 = std::max(x0 + 1, (c + 1) * spec.width / p.columns);
      float sum[3] = {0, 0, 0};
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
          const float* v = &px[(static_cast<size_t>(y) * spec.width + x) * channels];
          for (int k = 0; k < 3; ++k) sum[k] += linear ? DisplayFromLinear(v[k]) : v[k];
        }
      }
      const float n = static_cast<float>((y1 - y0) * (x1 - x0));
      for (int k = 0; k < 3; ++k) row[c * 3 + k] = std::clamp(sum[k] / n, 0.0f, 1.0f);
    }
    // Runs of cells close to the run's mean (the grid's faint lines and soft
    // shading cost no rectangles of their own), drawn in that mean quantised
    // to 5 bits a channel, so identical runs of the next rows can merge.
    for (int c0 = 0; c0 < p.columns;) {
      float sum[3] = {row[c0 * 3], row[c0 * 3 + 1], row[c0 * 3 + 2]};
      int c1 = c0 + 1;
      for (; c1 < p.columns; ++c1) {
        const float n = static_cast<float>(c1 - c0);
        bool close = true;
        for (int k = 0; k < 3; ++k) close = close && std::abs(row[c1 * 3 + k] - sum[k] / n) <= kTol;
        if (!close) break;
        for (int k = 0; k < 3; ++k) sum[k] += row[c1 * 3 + k];
      }
      int q[3];
      for (int k = 0; k < 3; ++k) {
        q[k] = static_cast<int>(std::lround(sum[k] / (c1 - c0) * 31.0f)) * 255 / 31;
      }
      const uint32_t colour = IM_COL32(q[0], q[1], q[2], 255);
      // The same run one row up grows down instead of adding a rectangle.
      auto above = open.find({c0, c1, colour});
      if (above != open.end()) {
        ++p.runs[above->second].rows;
        next_open[above->first] = above->second;
      } else {
        next_open[{c0, c1, colour}] = p.runs.size();
        p.runs.push_back({static_cast<uint16_t>(r), static_cast<uint16_t>(c0),
                          static_cast<uint16_t>(c1), 1, colour});
      }
      c0 = c1;
    }
  }
  return p;
}

// ---- RenderDialog -------------------------------------------------------------------

void RenderDialog::DrawMenu(EditorState& s) {
  const bool running = job_.Running();
  if (ImGui::MenuItem("Render Image", s.keymap.Label(Action::kRenderImage).c_str(), false,
                      s.CurrentClip() != nullptr && !running)) {
    RenderImage(s);
  }
  PublishItemAnchor(s, "render:image");
  if (ImGui::IsItemHovered() && s.CurrentClip() == nullptr) {
    ImGui::SetTooltip("Renders the current frame of a clip: choose a clip first");
  }
  if (ImGui::MenuItem("Render Animation...", s.keymap.Label(Action::kRenderAnimation).c_str()))
    OpenDialog(s);
  PublishItemAnchor(s, "render:animation");
  if (ImGui::MenuItem("View Last Render", nullptr, false, !last_path_.empty() || running)) {
    ViewLastRender(s);
  }
  PublishItemAnchor(s, "render:view_last");
  if (running) {
    ImGui::Separator();
    if (ImGui::MenuItem("Cancel Render")) job_.Cancel();
  }
}

void RenderDialog::OpenDialog(EditorState& s) {
  const bool stale = settings_project_ != s.path || settings_.clip < 0 ||
                     settings_.clip >= static_cast<int>(s.project.clips.size());
  if (stale) {
    settings_ = DefaultRenderSettings(s.project, s.current_clip >= 0 ? s.current_clip : 0);
    settings_project_ = s.path;
    settings_edited_pattern_ = false;
  }
  std::snprintf(output_, sizeof(output_), "%s", settings_.output.c_str());
  error_.clear();
  dialog_open_ = true;
  focus_dialog_ = true;
}

void RenderDialog::RenderImage(EditorState& s) {
  const core::Clip* clip = s.CurrentClip();
  if (clip == nullptr) {
    s.LogError("Render Image renders the current frame of a clip: choose a clip in the outliner");
    return;
  }
  if (settings_project_ != s.path || settings_.clip < 0 ||
      settings_.clip >= static_cast<int>(s.project.clips.size())) {
    settings_ = DefaultRenderSettings(s.project, s.current_clip);
    settings_project_ = s.path;
    settings_edited_pattern_ = false;
  }
  RenderSettings one = settings_;
  if (one.clip != s.current_clip) {
    one.clip = s.current_clip;
    one.output = DefaultRenderPattern(clip->name);
  }
  one.first_frame = one.last_frame = std::clamp(s.Frame(), 0, std::max(0, clip->FrameCount() - 1));
  Start(s, one);
}

void RenderDialog::ViewLastRender(EditorState& s) {
  window_open_ = true;
  if (!last_path_.empty()) ShowImage(s, last_path_, false);
}

void RenderDialog::Start(EditorState& s, const RenderSettings& settings) {
  if (job_.Running()) {
    error_ = "A render is running: wait for it or cancel it first";
    s.LogError("Render: " + error_);
    return;
  }
  core::Expected<RenderRequest> request =
      BuildRenderRequest(s.project, settings, RenderBaseFolder(s.path), s.camera);
  if (!request) {
    error_ = request.message();
    s.LogError("Render: " + error_);
    return;
  }
  error_.clear();
  const int frames = request->last_frame - request->first_frame + 1;
  const std::string what = frames == 1 ? "frame " + std::to_string(request->first_frame)
                                       : std::to_string(frames) + " frames";
  s.Log("Rendering " + what + " of '" + request->clip + "' to " + request->output);
  job_.Start(s.project, std::move(request).value());
  started_ = ImGui::GetTime();
  window_open_ = true;
}

void RenderDialog::Poll(EditorState& s) {
  if (job_.Running()) {
    // The Render window follows the frames as they are written, at most
    // twice a second (reading a frame back costs the UI thread a few ms).
    const std::string last = job_.LastPath();
    if (!last.empty() && last != preview_path_ && ImGui::GetTime() - preview_time_ > 0.5) {
      ShowImage(s, last, true);
      preview_time_ = ImGui::GetTime();
    }
    if (s.status == status_line_ || s.status.rfind("Rendering ", 0) == 0) {
      const int n = job_.FrameCount(), done = job_.FramesDone();
      status_line_ = "Rendering frame " + std::to_string(std::min(done + 1, n)) + " / " +
                     std::to_string(n) + " of '" + job_.request().clip + "'";
      s.status = status_line_;
    }
    return;
  }
  if (!job_.TakeFinished()) return;
  const int n = job_.FrameCount(), done = job_.FramesDone();
  const std::string dir = fs::path(job_.request().output).parent_path().string();
  outcome_ = !job_.status() ? "failed" : job_.cancelled() ? "cancelled" : "finished";
  if (!job_.status()) {
    error_ = job_.status().message();
    s.LogError("Render failed after " + std::to_string(done) + " of " + std::to_string(n) +
               " frames: " + error_);
  } else if (job_.cancelled()) {
    s.Log("Render cancelled: " + std::to_string(done) + " of " + std::to_string(n) +
          " frames written to " + dir);
  } else {
    char seconds[32];
    std::snprintf(seconds, sizeof(seconds), " in %.1f s", ImGui::GetTime() - started_);
    s.Log("Rendered " + std::to_string(done) + (done == 1 ? " frame" : " frames") + " of '" +
          job_.request().clip + "' to " + (done == 1 ? job_.LastPath() : dir) + seconds);
  }
  if (!job_.LastPath().empty()) {
    last_path_ = job_.LastPath();
    ShowImage(s, last_path_, true);
  }
}

void RenderDialog::ShowImage(EditorState& s, const std::string& path, bool reload) {
  if (!reload && path == preview_path_ && preview_error_.empty()) return;
  preview_path_ = path;
  core::Expected<ImagePreview> loaded = LoadImagePreview(path, kPreviewColumns);
  if (!loaded) {
    preview_ = ImagePreview{};
    preview_error_ = loaded.message();
    s.LogError("View Last Render: " + preview_error_);
    return;
  }
  preview_ = std::move(loaded).value();
  preview_error_.clear();
}

void RenderDialog::Draw(EditorState& s) {
  Poll(s);
  DrawSettings(s);
  DrawRenderWindow(s);
}

void RenderDialog::DrawProgress(EditorState& s) {
  const int n = job_.FrameCount(), done = job_.FramesDone();
  const std::string text =
      "Rendering frame " + std::to_string(std::min(done + 1, n)) + " / " + std::to_string(n);
  ImGui::ProgressBar(n > 0 ? static_cast<float>(done) / n : 0.0f,
                     ImVec2(-ImGui::GetFrameHeight() * 3.5f, 0), text.c_str());
  PublishItemAnchor(s, "render:progress");
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(-1, 0))) job_.Cancel();
  PublishItemAnchor(s, "render:cancel");
}

void RenderDialog::DrawSettings(EditorState& s) {
  if (!dialog_open_) return;
  // Top left of the viewport, beside the Render window (top right), so the
  // progress, the image and the character all stay in view.
  const EditorLayout& l = s.layout;
  ImGui::SetNextWindowPos(ImVec2(l.view_pos.x + 8, l.view_pos.y + 8), ImGuiCond_Appearing);
  ImGui::SetNextWindowSize(ImVec2(kDialogWidth, 0), ImGuiCond_Appearing);
  ImGui::SetNextWindowBgAlpha(0.98f);
  if (focus_dialog_) {
    ImGui::SetNextWindowFocus();
    focus_dialog_ = false;
  }
  bool open = true;
  if (!ImGui::Begin("Render Animation###render_dialog", &open,
                    ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                        ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    dialog_open_ = open;
    return;
  }
  const core::Project& p = s.project;
  if (settings_.clip >= static_cast<int>(p.clips.size())) settings_.clip = -1;
  const bool running = job_.Running();
  auto edited = [&]() { error_.clear(); };

  ImGui::BeginDisabled(running);
  Label("Clip");
  ImGui::SetNextItemWidth(-1);
  const std::string clip_name = settings_.clip >= 0 ? p.clips[settings_.clip].name : "(none)";
  if (ImGui::BeginCombo("##clip", clip_name.c_str())) {
    for (int i = 0; i < static_cast<int>(p.clips.size()); ++i) {
      if (ImGui::Selectable(p.clips[i].name.c_str(), i == settings_.clip)) {
        settings_.clip = i;
        settings_.first_frame = 0;
        settings_.last_frame = std::max(0, p.clips[i].FrameCount() - 1);
        if (!settings_edited_pattern_) {
          settings_.output = DefaultRenderPattern(p.clips[i].name);
          std::snprintf(output_, sizeof(output_), "%s", settings_.output.c_str());
        }
        edited();
      }
      PublishItemAnchor(s, "render:clip:" + p.clips[i].name);
    }
    ImGui::EndCombo();
  }
  PublishItemAnchor(s, "render:clip");

  const core::Clip* clip = settings_.clip >= 0 ? &p.clips[settings_.clip] : nullptr;
  Label("Frames");
  const float half = (ImGui::GetContentRegionAvail().x - 96.0f) * 0.5f;
  ImGui::SetNextItemWidth(half);
  if (ImGui::InputInt("##first", &settings_.first_frame)) edited();
  PublishItemAnchor(s, "render:first");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(half);
  if (ImGui::InputInt("##last", &settings_.last_frame)) edited();
  PublishItemAnchor(s, "render:last");
  ImGui::SameLine();
  if (ImGui::Button("Whole clip", ImVec2(-1, 0)) && clip != nullptr) {
    settings_.first_frame = 0;
    settings_.last_frame = std::max(0, clip->FrameCount() - 1);
    edited();
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Reset the range to the clip's frames");
  if (clip != nullptr) {
    ImGui::SetCursorPosX(96.0f + ImGui::GetStyle().FramePadding.x);
    const int count = settings_.last_frame - settings_.first_frame + 1;
    ImGui::TextDisabled("%d frame%s of %d (0-%d at %.0f fps)", std::max(count, 0),
                        count == 1 ? "" : "s", clip->FrameCount(), clip->FrameCount() - 1,
                        clip->frame_rate);
  }

  Label("Output");
  ImGui::SetNextItemWidth(-ImGui::CalcTextSize("Browse...").x -
                          ImGui::GetStyle().FramePadding.x * 2 - ImGui::GetStyle().ItemSpacing.x);
  if (ImGui::InputText("##output", output_, sizeof(output_))) {
    settings_.output = output_;
    settings_edited_pattern_ = true;
    edited();
  }
  PublishItemAnchor(s, "render:output");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("#### is replaced by the frame number; relative to the project's folder");
  }
  ImGui::SameLine();
  if (ImGui::Button("Browse...")) {
    const std::string base = RenderBaseFolder(s.path);
    fs::path out(settings_.output);
    if (out.is_relative()) out = fs::path(base) / out;
    std::error_code ec;
    const std::string folder =
        fs::is_directory(out.parent_path(), ec) ? out.parent_path().string() : base;
    browse_.Open(FileDialogMode::kRender, "Render output", folder, out.filename().string(), []() {
      ImGui::TextDisabled("A run of # in the name becomes the frame number: walk_####.png");
    });
  }
  PublishItemAnchor(s, "render:browse");

  Label("Format");
  const std::string ext = Extension(settings_.output);
  if (ImGui::RadioButton("PNG", ext == ".png")) {
    settings_.output = WithExtension(settings_.output, ".png");
    std::snprintf(output_, sizeof(output_), "%s", settings_.output.c_str());
    edited();
  }
  PublishItemAnchor(s, "render:png");
  ImGui::SameLine();
  if (ImGui::RadioButton("EXR", ext == ".exr")) {
    settings_.output = WithExtension(settings_.output, ".exr");
    std::snprintf(output_, sizeof(output_), "%s", settings_.output.c_str());
    edited();
  }
  PublishItemAnchor(s, "render:exr");
  ImGui::SameLine();
  const std::string format = RenderFormatName(settings_.output);
  if (format.empty()) {
    ImGui::TextColored(ErrorColour(), "the name must end in .png or .exr");
  } else {
    ImGui::TextDisabled("%s", format.c_str());
  }

  Label("Resolution");
  ImGui::SetNextItemWidth(90);
  if (ImGui::InputInt("##width", &settings_.width, 0)) edited();
  PublishItemAnchor(s, "render:width");
  ImGui::SameLine();
  ImGui::TextUnformatted("x");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  if (ImGui::InputInt("##height", &settings_.height, 0)) edited();
  PublishItemAnchor(s, "render:height");
  static constexpr int kPresets[][2] = {{640, 360}, {1280, 720}, {1920, 1080}};
  for (const auto& preset : kPresets) {
    ImGui::SameLine();
    const std::string label = std::to_string(preset[1]) + "p";
    if (ImGui::SmallButton(label.c_str())) {
      settings_.width = preset[0];
      settings_.height = preset[1];
      edited();
    }
  }

  Label("Camera");
  ImGui::SetNextItemWidth(-1);
  if (ImGui::BeginCombo("##camera", CameraLabel(p, settings_.camera).c_str())) {
    for (int c = kViewportCamera; c < static_cast<int>(p.scene.cameras.size()); ++c) {
      if (ImGui::Selectable(CameraLabel(p, c).c_str(), c == settings_.camera)) {
        settings_.camera = c;
        edited();
      }
      PublishItemAnchor(s, c == kViewportCamera ? std::string("render:camera:viewport")
                           : c == kFitCamera    ? std::string("render:camera:fit")
                                                : "render:camera:" + p.scene.cameras[c].name);
    }
    ImGui::EndCombo();
  }
  PublishItemAnchor(s, "render:camera");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(settings_.camera == kViewportCamera
                          ? "The viewport's view when the render starts"
                          : "Frames the character over the whole range, as kinevo-cli render");
  }
  ImGui::EndDisabled();

  if (!error_.empty()) {
    ImGui::Spacing();
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + kDialogWidth - 20.0f);
    ImGui::TextColored(ErrorColour(), "%s", error_.c_str());
    ImGui::PopTextWrapPos();
    PublishItemAnchor(s, "render:error");
  }
  ImGui::Separator();
  if (running) {
    DrawProgress(s);
  } else {
    if (ImGui::Button("Render", ImVec2(120, 0))) {
      settings_.output = output_;
      Start(s, settings_);
    }
    PublishItemAnchor(s, "render:start");
    ImGui::SameLine();
    if (ImGui::Button("Close", ImVec2(120, 0))) open = false;
    PublishItemAnchor(s, "render:close");
  }
  if (ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows) && !ImGui::IsAnyItemActive() &&
      ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false)) {
    open = false;
  }
  ImGui::End();
  dialog_open_ = open;
}

void RenderDialog::DrawRenderWindow(EditorState& s) {
  if (!window_open_) return;
  // Top right of the viewport, small enough to leave the character in view;
  // the animator can resize it (the image scales with it).
  const EditorLayout& l = s.layout;
  const float w = std::clamp(l.view_size.x - kDialogWidth - 24.0f, 260.0f, 640.0f);
  const float h = w * 9.0f / 16.0f + ImGui::GetFrameHeight() * 3.2f;
  ImGui::SetNextWindowPos(ImVec2(l.view_pos.x + l.view_size.x - 8, l.view_pos.y + 8),
                          ImGuiCond_Appearing, ImVec2(1.0f, 0.0f));
  ImGui::SetNextWindowSize(ImVec2(w, h), ImGuiCond_Appearing);
  ImGui::SetNextWindowSizeConstraints(ImVec2(200, 120), ImVec2(4096, 4096));
  ImGui::SetNextWindowBgAlpha(0.98f);
  bool open = true;
  std::string title = "Render";
  if (job_.Running()) {
    title += " \u2014 '" + job_.request().clip + "'";
  } else if (!preview_path_.empty()) {
    title += " \u2014 " + fs::path(preview_path_).filename().string();
  }
  title += "###render_window";
  if (!ImGui::Begin(title.c_str(), &open,
                    ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                        ImGuiWindowFlags_NoScrollbar)) {
    ImGui::End();
    window_open_ = open;
    return;
  }
  if (job_.Running()) DrawProgress(s);
  if (!preview_error_.empty()) {
    ImGui::TextColored(ErrorColour(), "%s", preview_error_.c_str());
  } else if (preview_.columns > 0) {
    // The image, fitted into the window, drawn as runs of colour.
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float text_h = ImGui::GetTextLineHeightWithSpacing() * 2.0f;
    const float scale =
        std::max(0.05f, std::min(avail.x / preview_.columns, (avail.y - text_h) / preview_.rows));
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    for (const ImagePreview::Run& run : preview_.runs) {
      draw->AddRectFilled(
          ImVec2(origin.x + run.x0 * scale, origin.y + run.row * scale),
          ImVec2(origin.x + run.x1 * scale, origin.y + (run.row + run.rows) * scale), run.colour);
    }
    ImGui::Dummy(ImVec2(preview_.columns * scale, preview_.rows * scale));
    PublishItemAnchor(s, job_.Running() ? "render:image_shown" : "render:" + outcome_);
    std::error_code ec;
    const uintmax_t bytes = fs::file_size(preview_path_, ec);
    ImGui::TextDisabled("%d x %d  %s  %.0f KB", preview_.width, preview_.height,
                        RenderFormatName(preview_path_).c_str(), ec ? 0.0 : bytes / 1024.0);
    ImGui::TextUnformatted(preview_path_.c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", preview_path_.c_str());
  } else if (!job_.Running()) {
    ImGui::TextDisabled("Nothing rendered yet: Render > Render Image (F12)");
  }
  if (!job_.Running() && !error_.empty() && preview_.columns == 0) {
    ImGui::TextColored(ErrorColour(), "%s", error_.c_str());
  }
  ImGui::End();
  window_open_ = open;
}

void RenderDialog::DrawModals(EditorState& s) {
  if (browse_.Draw(s)) {
    settings_.output = browse_.path();
    std::snprintf(output_, sizeof(output_), "%s", settings_.output.c_str());
    settings_edited_pattern_ = true;
    error_.clear();
  }
}

}  // namespace kinevo::ui
