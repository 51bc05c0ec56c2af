// `kinevo-cli evolve-experiments`: the two experiments of Zakaria's paper
// (§4), without and with the classifier constraint, and a simulated user
// driving ranking-only evolution, run over many seeds on the demo's walker
// and humanoid and written as a Markdown report (docs/EVOLUTION_RESULTS.md).
// The experiments themselves are session/evolution/experiments.h; this
// command parses, runs them and prints. A documentation artefact, not a test.
#pragma once

#include "app/cli/cli_args.h"

namespace kinevo::app {

int RunEvolveExperimentsCommand(Args args);

}  // namespace kinevo::app
