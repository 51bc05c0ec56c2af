// `kinevo-cli evolve-experiments`: the two experiments of Zakaria's paper
// (§4) run over many seeds on the demo's walker and humanoid, written as a
// Markdown report (docs/EVOLUTION_RESULTS.md). A documentation artefact, not
// a test.
#pragma once

#include <span>
#include <string_view>

namespace kinevo::app {

int RunEvolveExperimentsCommand(std::span<const std::string_view> args);

}  // namespace kinevo::app
