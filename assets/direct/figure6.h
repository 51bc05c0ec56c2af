// The motion-fusion scenario of paper 002's figure 6, built in code (written
// to assets/direct/figure6.kinevo by kinevo-make-direct, and used by
// bench/direct_bench.cpp): four humanoids with the demo's walk, a door lower
// than they are, a barrier, a handshake and a head-on meeting, directed
// through the project's "direct" extension (docs/DIRECTING.md). The scene's
// props only draw the obstacles; the solver reads the ones in the extension.
#pragma once

#include "core/project/project.h"

namespace kinevo::assets {

core::Project MakeFigure6Project();

}  // namespace kinevo::assets
