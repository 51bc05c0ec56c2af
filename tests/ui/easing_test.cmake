# ui.easing: runs tests/ui/easing.script with `kinevo --script` under Xvfb: a
# motion keyed from scratch, then the curve editor driven by clicks and keys
# (select keys, the Ctrl+E easing grid, the T menu, undo / redo, a key drag,
# save and reopen), with state and pixel assertions in the script; then checks
# that a click on an anchor that is not on screen fails naming near anchors.
# Variables: KINEVO, PROJECT, SCRIPT, OUT_DIR.
find_program(XVFB_RUN xvfb-run REQUIRED)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
execute_process(
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" ${KINEVO} ${PROJECT} --script ${SCRIPT}
  WORKING_DIRECTORY ${OUT_DIR}
  OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr RESULT_VARIABLE rc TIMEOUT 180)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the scripted curve-editor session failed (${rc}):\n${stdout}\n${stderr}")
endif()
foreach(f eased.kinevo eased.png)
  if(NOT EXISTS ${OUT_DIR}/${f})
    message(FATAL_ERROR "the script did not write ${f}")
  endif()
endforeach()
file(READ ${OUT_DIR}/eased.kinevo saved)
if(NOT saved MATCHES "\"easing\": \"back[.]out\"")
  message(FATAL_ERROR "eased.kinevo does not hold the back.out easing")
endif()

file(WRITE ${OUT_DIR}/missing.script
     "clip walk\nselect l_elbow\nclick @tab:Curves\nwait 2\nclick @curve.key:l_elbow.rx:99\n")
execute_process(
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" ${KINEVO} ${PROJECT} --script ${OUT_DIR}/missing.script
  WORKING_DIRECTORY ${OUT_DIR}
  OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr RESULT_VARIABLE rc TIMEOUT 120)
if(rc EQUAL 0 OR NOT stderr MATCHES "missing.script:5: 'click' no anchor 'curve.key:l_elbow.rx:99' on screen \\(nearest: curve.key:l_elbow.rx:")
  message(FATAL_ERROR "a click on a missing anchor must fail naming near ones; got rc=${rc}:\n${stderr}")
endif()
