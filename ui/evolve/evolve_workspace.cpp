#include "ui/evolve/evolve_workspace.h"

#include "ui/editor_state.h"

namespace kinevo::ui {

// First commit: the API only; every body below fails with "not implemented".
namespace {
core::Status NotImplemented() {
  return core::Status::Error("evolve workspace: not implemented");
}
}  // namespace

struct EvolveWorkspace::Impl {
  std::string character;
};

nlohmann::json EvolveWorkspaceSetup::ToConfig() const {
  return nlohmann::json::object();
}
core::Expected<EvolveWorkspaceSetup> EvolveWorkspaceSetup::FromConfig(const nlohmann::json&,
                                                                      const std::string&) {
  return NotImplemented();
}
std::vector<std::string> ValidateEvolveSetup(const core::Project&, const EvolveWorkspaceSetup&) {
  return {"not implemented"};
}
uint64_t CartesianSize(const core::Project&, const EvolveWorkspaceSetup&) {
  return 0;
}
core::Expected<std::vector<PreviewCandidate>> FirstPopulationPreview(const core::Project&,
                                                                     const EvolveWorkspaceSetup&) {
  return NotImplemented();
}
core::Status MarkInteresting(const core::Project&, EvolveWorkspaceSetup&, const std::string&,
                             const std::vector<int>&, bool) {
  return NotImplemented();
}

EvolveWorkspace::EvolveWorkspace() : impl_(std::make_unique<Impl>()) {}
EvolveWorkspace::~EvolveWorkspace() = default;
bool EvolveWorkspace::Start(EditorState&) {
  return false;
}
bool EvolveWorkspace::NextGeneration(EditorState&) {
  return false;
}
bool EvolveWorkspace::RunGenerations(EditorState&, int) {
  return false;
}
void EvolveWorkspace::Cancel() {}
bool EvolveWorkspace::Busy() const {
  return false;
}
EvolveProgress EvolveWorkspace::Progress() const {
  return {};
}
void EvolveWorkspace::Poll(EditorState&) {}
bool EvolveWorkspace::HasSession() const {
  return false;
}
int EvolveWorkspace::CurrentRecord() const {
  return -1;
}
int EvolveWorkspace::Generation() const {
  return -1;
}
int EvolveWorkspace::CandidateCount() const {
  return 0;
}
std::vector<EvolveTile> EvolveWorkspace::Grid() const {
  return {};
}
std::vector<EvolveTile> EvolveWorkspace::AllTiles() const {
  return {};
}
bool EvolveWorkspace::CandidatePose(int, float, std::vector<float>&) const {
  return false;
}
float EvolveWorkspace::CandidateDuration() const {
  return 0.0f;
}
const std::string& EvolveWorkspace::Character() const {
  return impl_->character;
}
bool EvolveWorkspace::MoveCandidate(EditorState&, uint64_t, int) {
  return false;
}
bool EvolveWorkspace::SetRank(EditorState&, uint64_t, int) {
  return false;
}
bool EvolveWorkspace::ThumbsUp(EditorState&, uint64_t) {
  return false;
}
bool EvolveWorkspace::ThumbsDown(EditorState&, uint64_t) {
  return false;
}
bool EvolveWorkspace::ClearRanking(EditorState&) {
  return false;
}
bool EvolveWorkspace::TogglePickParent(EditorState&, uint64_t) {
  return false;
}
std::vector<uint64_t> EvolveWorkspace::Ranking() const {
  return {};
}
std::vector<EvolveHistoryPoint> EvolveWorkspace::History() const {
  return {};
}
bool EvolveWorkspace::GoTo(EditorState&, int) {
  return false;
}
std::string EvolveWorkspace::Keep(EditorState&, uint64_t, const std::string&) {
  return "";
}
void EvolveWorkspace::SetWorkerHookForTest(std::function<void()>) {}

}  // namespace kinevo::ui
