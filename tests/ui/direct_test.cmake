# ui.direct: runs tests/ui/direct.script with `kinevo --script` under Xvfb on
# assets/direct/figure6.kinevo: Window > Direct..., the viewport's Direct
# tool deletes anna's path and draws her a new one by clicks on the ground,
# Solve, the clips asserted (anna's root ends at her last point), undone. Checks the screenshot was written at the window's
# size, and that a script asserting a clip before Solve fails (the
# assertions can fail).
# Variables: KINEVO, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(direct.png direct_table.png)
if(NOT session_stdout MATCHES "screenshot direct[.]png 1280x720")
  message(FATAL_ERROR "no 1280x720 screenshot line for direct.png in:\n${session_stdout}")
endif()
kinevo_expect_script_error(
  unsolved.script
  "wait 2\nclick @menu:Window\nwait 2\nclick @window:direct\nwait 2\nassert_clip direct_anna\n"
  "unsolved.script:6: ")
