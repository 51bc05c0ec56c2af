#pragma once

// The `kinevo` editor program: command line, window, renderer and main loop.
// A library function, not main(), so the editor frame bench
// (bench/editor_frame_bench.cpp) runs the same loop in its own process.

namespace kinevo::app {

// Usage: kinevo [PROJECT] [--screenshot OUT.png] [--frames N] [--time T]
//               [--select JOINT] [--clip NAME] [--size WxH] [--curves]
//               [--script FILE] [--play] [--frame-stats OUT.json]
//               [--preferences FILE] [--autosave-seconds S] [--start-screen]
// Returns the process exit code: 0, 1 (cannot run: no display, unreadable
// project, a failed frame), 2 (bad arguments).
int RunEditor(int argc, char** argv);

}  // namespace kinevo::app
