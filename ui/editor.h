#pragma once

// The Kinevo editor: window, viewport and panels. RunEditor is the whole
// program behind the `kinevo` executable so app/ stays a thin main().

namespace kinevo::ui {

// Usage: kinevo [PROJECT] [--screenshot OUT.png] [--frames N] [--time T]
//               [--select JOINT] [--clip NAME] [--size WxH] [--curves]
// Returns the process exit code.
int RunEditor(int argc, char** argv);

}  // namespace kinevo::ui
