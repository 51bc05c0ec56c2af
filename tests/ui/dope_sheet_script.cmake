# ui.dope_sheet: runs tests/ui/dope_sheet.script with `kinevo --script` under
# Xvfb (box-select, drag, undo / redo, copy / paste, delete in the dope sheet;
# the track view's anchors), then checks its screenshot.
# Variables: KINEVO, CHECK, PROJECT, SCRIPT, OUT_DIR.
find_program(XVFB_RUN xvfb-run REQUIRED)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
execute_process(
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" ${KINEVO} ${PROJECT} --script ${SCRIPT}
  WORKING_DIRECTORY ${OUT_DIR}
  OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr RESULT_VARIABLE rc TIMEOUT 200)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the dope sheet session failed (${rc}):\n${stdout}\n${stderr}")
endif()
foreach(png dope_sheet.png tracks.png)
  if(NOT EXISTS ${OUT_DIR}/${png})
    message(FATAL_ERROR "the script did not write ${png}")
  endif()
endforeach()
if(NOT stdout MATCHES "dope_sheet.png 1280x720 selected_pixel (-?[0-9.]+) (-?[0-9.]+)")
  message(FATAL_ERROR "no screenshot line in:\n${stdout}")
endif()
execute_process(COMMAND ${CHECK} ${OUT_DIR}/dope_sheet.png 1280 720 ${CMAKE_MATCH_1} ${CMAKE_MATCH_2}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "dope sheet screenshot check failed")
endif()
