# ui.rules: runs tests/ui/rules.script with `kinevo --script` under Xvfb on
# the demo project: the Rules window steps, draws, bakes a Life board and a
# plant, and everything undoes. Checks the screenshot was written at the
# window's size, and that a wrong board assertion fails (the assertions can
# fail).
# Variables: KINEVO, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(rules.png rules_drive.png)
if(NOT session_stdout MATCHES "screenshot rules[.]png 1280x720")
  message(FATAL_ERROR "no 1280x720 screenshot line for rules.png in:\n${session_stdout}")
endif()
kinevo_expect_script_error(
  unstepped.script
  "wait 2\nclick @menu:Window\nwait 2\nclick @window:rules\nwait 2\nclick @rules.step\nwait 1\nassert_rules 0 5\n"
  "unstepped.script:8: ")
