# ui.gizmo: runs tests/ui/gizmo.script with `kinevo --script` under Xvfb (ring
# drags through the gizmo's anchors, limits, an IK drag and Key chain, with
# assertions on values, keys and ring pixels), then checks both screenshots.
# Variables: KINEVO, CHECK, PROJECT, SCRIPT, OUT_DIR.
find_program(XVFB_RUN xvfb-run REQUIRED)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
execute_process(
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" ${KINEVO} ${PROJECT} --script ${SCRIPT}
  WORKING_DIRECTORY ${OUT_DIR}
  OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr RESULT_VARIABLE rc TIMEOUT 120)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the gizmo session failed (${rc}):\n${stdout}\n${stderr}")
endif()
foreach(shot gizmo_rotate gizmo_ik)
  if(NOT stdout MATCHES "screenshot ${shot}.png [0-9]+x[0-9]+ selected_pixel (-?[0-9.]+) (-?[0-9.]+)")
    message(FATAL_ERROR "no ${shot} screenshot line in:\n${stdout}")
  endif()
  # The selected joint (l_upper_arm, then the dragged l_wrist) shows orange where it projects.
  execute_process(COMMAND ${CHECK} ${OUT_DIR}/${shot}.png 1280 720 ${CMAKE_MATCH_1} ${CMAKE_MATCH_2}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${shot}.png check failed")
  endif()
endforeach()
