// kinevo-cli mogen: train the MoGen generator on captures, complete a clip's
// uncontrolled DOFs with it, and measure its accuracy (docs/MOGEN.md).
#pragma once

#include <span>
#include <string_view>

namespace kinevo::app {

int RunMogenCommand(std::span<const std::string_view> args);

}  // namespace kinevo::app
