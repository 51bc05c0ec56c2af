// `kinevo-cli metrics`: the procedural-animation thesis's measures (D, R, C,
// P, Feel; core/clip/metrics.h) for a project's clips, and the reference
// table of docs/PROCEDURAL.md.
#pragma once

#include <span>
#include <string_view>

namespace kinevo::app {

// kinevo-cli metrics (PROJECT [--clip NAME] [--channels] [--json] | --table)
int RunMetricsCommand(std::span<const std::string_view> args);

}  // namespace kinevo::app
