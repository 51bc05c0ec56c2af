# ui.crowd: runs tests/ui/crowd.script with `kinevo --script` under Xvfb on
# the demo: Window > Crowd..., Make crowd, Play, the agents asserted to have
# walked and kept apart, undone. Checks the screenshot was written at the
# window's size, and that a script asserting a crowd before one is made
# fails (the assertion can fail).
# Variables: KINEVO, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(crowd.png)
if(NOT session_stdout MATCHES "screenshot crowd[.]png 1280x720")
  message(FATAL_ERROR "no 1280x720 screenshot line for crowd.png in:\n${session_stdout}")
endif()
kinevo_expect_script_error(
  nocrowd.script
  "wait 2\nclick @menu:Window\nwait 2\nclick @window:crowd\nwait 2\nassert_crowd 1000 0 0.5\n"
  "nocrowd.script:6: assert_crowd: no crowd plays")
