// kinevo-cli direct: solve the project's directed characters (motion fusion,
// docs/DIRECTING.md) headless and report what the system decided.
#pragma once

#include <span>
#include <string_view>

namespace kinevo::app {

// kinevo-cli direct PROJECT -o OUT.kinevo [--fps N] [--horizon S]
int RunDirectCommand(std::span<const std::string_view> args);

}  // namespace kinevo::app
