// `kinevo-cli evolve`: a genetic algorithm run described by a JSON config
// (layout in docs/EVOLUTION.md, "The evolve command"). The run itself is a
// session::EvolutionSession (session/evolution/), which the editor drives
// too; this file parses arguments, prints progress and saves.
#pragma once

#include <span>
#include <string_view>

namespace kinevo::app {

// The subcommand: kinevo-cli evolve PROJECT --config FILE -o OUT.
int RunEvolveCommand(std::span<const std::string_view> args);

}  // namespace kinevo::app
