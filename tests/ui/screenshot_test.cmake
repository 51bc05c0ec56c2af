# ui.screenshot: runs `kinevo --screenshot` under Xvfb on the demo project with
# a joint selected, then checks the PNG (size, not uniform, selection colour at
# the joint's projection); then again with no selection as a negative control.
# Variables: KINEVO, CHECK, PROJECT, OUT_DIR; EXPECT_PRESENT (optional): a
# regex the editor's "present MODE" line must match, so a run meant for one
# presentation path fails if it silently took the other.
find_program(XVFB_RUN xvfb-run REQUIRED)
file(MAKE_DIRECTORY ${OUT_DIR})

function(run_shot out select_args result_var)
  execute_process(
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" ${KINEVO} ${PROJECT} --screenshot ${out}
            --frames 3 --time 0.6 ${select_args}
    OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr RESULT_VARIABLE rc TIMEOUT 120)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "kinevo --screenshot failed (${rc}):\n${stdout}\n${stderr}")
  endif()
  if(NOT stdout MATCHES "screenshot [^ ]+ ([0-9]+)x([0-9]+) selected_pixel (-?[0-9.]+) (-?[0-9.]+)")
    message(FATAL_ERROR "unexpected kinevo output:\n${stdout}\n${stderr}")
  endif()
  set(${result_var} "${CMAKE_MATCH_1};${CMAKE_MATCH_2};${CMAKE_MATCH_3};${CMAKE_MATCH_4}" PARENT_SCOPE)
  if(DEFINED EXPECT_PRESENT AND NOT stdout MATCHES "present (${EXPECT_PRESENT})\n")
    message(FATAL_ERROR "expected presentation '${EXPECT_PRESENT}', the editor said:\n${stdout}")
  endif()
endfunction()

run_shot(${OUT_DIR}/selected.png "--select;l_elbow" shot)
list(GET shot 0 w)
list(GET shot 1 h)
list(GET shot 2 x)
list(GET shot 3 y)
if(NOT w EQUAL 1280 OR NOT h EQUAL 720)
  message(FATAL_ERROR "screenshot is ${w}x${h}, expected 1280x720")
endif()
if(x LESS 0 OR y LESS 0)
  message(FATAL_ERROR "the selected joint l_elbow does not project into the viewport")
endif()
execute_process(COMMAND ${CHECK} ${OUT_DIR}/selected.png 1280 720 ${x} ${y} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "selected screenshot check failed")
endif()

run_shot(${OUT_DIR}/unselected.png "" shot)
execute_process(COMMAND ${CHECK} ${OUT_DIR}/unselected.png 1280 720 ${x} ${y} --absent RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "unselected screenshot check failed")
endif()
