# ui.easing: runs tests/ui/easing.script with `kinevo --script` under Xvfb: a
# motion keyed from scratch, then the curve editor driven by clicks and keys
# (select keys, the Ctrl+E easing grid, the T menu, undo / redo, a key drag,
# save and reopen), with state and pixel assertions in the script; then checks
# that a click on an anchor that is not on screen fails naming near anchors.
# Variables: KINEVO, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(eased.kinevo eased.png)
file(READ ${OUT_DIR}/eased.kinevo saved)
if(NOT saved MATCHES "\"easing\": \"back[.]out\"")
  message(FATAL_ERROR "eased.kinevo does not hold the back.out easing")
endif()
kinevo_expect_script_error(
  missing.script "clip walk\nselect l_elbow\nclick @tab:Curves\nwait 2\nclick @curve.key:l_elbow.rx:99\n"
  "missing.script:5: 'click' no anchor 'curve.key:l_elbow.rx:99' on screen \\(nearest: curve.key:l_elbow.rx:")
