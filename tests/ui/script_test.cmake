# ui.script: runs tests/ui/keying.script with `kinevo --script` under Xvfb
# (keying, undo/redo, save/reload with assertions), checks its screenshot, and
# checks that a failing assertion makes kinevo exit non-zero naming the line.
# Variables: KINEVO, CHECK, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(keyed.kinevo)
kinevo_check_screenshot(scripted.png)
kinevo_expect_script_error(failing.script "clip walk\nselect l_elbow\nassert_keys l_elbow.ry 5\n"
                           "failing.script:3: assert_keys l_elbow.ry: 0 keys, expected 5")
