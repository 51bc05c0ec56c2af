# ui.script: runs tests/ui/keying.script with `kinevo --script` under Xvfb
# (keying, undo/redo, save/reload with assertions), checks its screenshot, and
# checks that a failing assertion makes kinevo exit non-zero.
# Variables: KINEVO, CHECK, PROJECT, SCRIPT, OUT_DIR.
find_program(XVFB_RUN xvfb-run REQUIRED)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
execute_process(
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" ${KINEVO} ${PROJECT} --script ${SCRIPT}
  WORKING_DIRECTORY ${OUT_DIR}
  OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr RESULT_VARIABLE rc TIMEOUT 120)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the scripted session failed (${rc}):\n${stdout}\n${stderr}")
endif()
if(NOT EXISTS ${OUT_DIR}/keyed.kinevo)
  message(FATAL_ERROR "the script did not save keyed.kinevo")
endif()
if(NOT stdout MATCHES "selected_pixel (-?[0-9.]+) (-?[0-9.]+)")
  message(FATAL_ERROR "no screenshot line in:\n${stdout}")
endif()
execute_process(COMMAND ${CHECK} ${OUT_DIR}/scripted.png 1280 720 ${CMAKE_MATCH_1} ${CMAKE_MATCH_2} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "scripted screenshot check failed")
endif()

file(WRITE ${OUT_DIR}/failing.script "clip walk\nselect l_elbow\nassert_keys l_elbow.ry 5\n")
execute_process(
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" ${KINEVO} ${PROJECT} --script ${OUT_DIR}/failing.script
  WORKING_DIRECTORY ${OUT_DIR}
  OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr RESULT_VARIABLE rc TIMEOUT 120)
if(rc EQUAL 0 OR NOT stderr MATCHES "failing.script:3: assert_keys l_elbow.ry: 0 keys, expected 5")
  message(FATAL_ERROR "a failing assertion must exit non-zero naming the line; got rc=${rc}:\n${stderr}")
endif()
