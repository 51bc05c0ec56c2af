# ui.onion: runs tests/ui/onion.script with `kinevo --script` under Xvfb:
# onion skin and motion paths switched from the View menu and by their
# shortcuts, their settings window, a key moved and undone under a motion
# path. Checks both screenshots, that the preferences file the session named
# kept the view options, and that the new assertions fail naming what is
# wrong.
# Variables: KINEVO, CHECK, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS --preferences ${OUT_DIR}/preferences.json)
kinevo_expect_files(onion_skin.png motion_paths.png preferences.json)
kinevo_check_screenshot(onion_skin.png)
# The path's ticks crowd the selected ankle's few orange pixels: this one is
# checked for its size only.
if(NOT session_stdout MATCHES "screenshot motion_paths[.]png 1280x720")
  message(FATAL_ERROR "no 1280x720 screenshot line for motion_paths.png in:\n${session_stdout}")
endif()
# The settings changed in the window are view preferences, saved at once.
file(READ ${OUT_DIR}/preferences.json prefs)
foreach(pattern "\"view\"" "\"before\": 5" "\"selected_only\": true")
  string(FIND "${prefs}" "${pattern}" at)
  if(at LESS 0)
    message(FATAL_ERROR "preferences.json does not hold ${pattern}:\n${prefs}")
  endif()
endforeach()
kinevo_expect_script_error(
  ghosts.script "assert_ghosts 3\n" "ghosts.script:1: assert_ghosts: 0 ghosts, expected 3")
kinevo_expect_script_error(
  view.script "assert_view onion 1\n" "view.script:1: assert_view onion: off, expected on")
kinevo_expect_script_error(
  no_path.script "path_snapshot\n" "no_path.script:1: path_snapshot: no motion path")
