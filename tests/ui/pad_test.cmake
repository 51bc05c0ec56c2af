# ui.pad: runs tests/ui/pad.script with `kinevo --script` under Xvfb: the
# draw-ahead pad opened from Window > Draw-ahead pad..., a square drawn four
# times with scripted drags, the draw-ahead asserted on screen and near the
# drawing, then the autopilot asserted to draw on its own near the square
# for three seconds. Checks both screenshots were written at the window's
# size, and that the pad's published values are absent before anything
# was drawn (the assertions can fail).
# Variables: KINEVO, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(pad.png pad_autopilot.png)
foreach(name pad.png pad_autopilot.png)
  string(REPLACE "." "[.]" pattern "${name}")
  if(NOT session_stdout MATCHES "screenshot ${pattern} 1280x720")
    message(FATAL_ERROR "no 1280x720 screenshot line for ${name} in:\n${session_stdout}")
  endif()
endforeach()
kinevo_expect_script_error(
  no_drawing.script
  "wait 2\nclick @menu:Window\nwait 2\nclick @window:pad\nwait 2\nassert_anchor pad.prediction\n"
  "no_drawing.script:6: no anchor 'pad.prediction' on screen")
kinevo_expect_script_error(
  no_autopilot.script
  "wait 2\nclick @menu:Window\nwait 2\nclick @window:pad\nwait 2\nclick @pad.autopilot\nwait 5\nassert_anchor pad.autopilot.pen\n"
  "no_autopilot.script:8: no anchor 'pad.autopilot.pen' on screen")
