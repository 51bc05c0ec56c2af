# Shared steps of the scripted editor sessions under Xvfb (ui.script,
# ui.easing, ui.gizmo, ui.dope_sheet, ui.files). Include it after setting
# KINEVO, PROJECT, OUT_DIR and (for screenshot checks) CHECK.
find_program(XVFB_RUN xvfb-run REQUIRED)

# kinevo_session(SCRIPT PASS|FAIL [EXTRA ARGS...]): runs `kinevo PROJECT
# --script SCRIPT EXTRA...` in OUT_DIR. PASS fails the test unless kinevo
# exits 0; FAIL unless it exits non-zero. Leaves session_stdout and
# session_stderr in the caller's scope. SESSION_TIMEOUT (seconds, default 200)
# bounds the run.
function(kinevo_session script expect)
  if(NOT SESSION_TIMEOUT)
    set(SESSION_TIMEOUT 200)
  endif()
  execute_process(
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" ${KINEVO} ${PROJECT} --script ${script} ${ARGN}
    WORKING_DIRECTORY ${OUT_DIR}
    OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc TIMEOUT ${SESSION_TIMEOUT})
  # In the ASan + UBSan tree a sanitizer report fails the test even when the
  # session is expected to exit non-zero.
  if(err MATCHES "ERROR: (Address|Leak)Sanitizer|runtime error: ")
    message(FATAL_ERROR "sanitizer report in the session ${script}:\n${out}\n${err}")
  endif()
  if(expect STREQUAL "PASS" AND NOT rc EQUAL 0)
    message(FATAL_ERROR "the session ${script} failed (${rc}):\n${out}\n${err}")
  endif()
  if(expect STREQUAL "FAIL" AND rc EQUAL 0)
    message(FATAL_ERROR "the session ${script} should have failed, but exited 0:\n${out}\n${err}")
  endif()
  set(session_stdout "${out}" PARENT_SCOPE)
  set(session_stderr "${err}" PARENT_SCOPE)
endfunction()

# kinevo_expect_files(FILE...): each must exist in OUT_DIR.
function(kinevo_expect_files)
  foreach(f ${ARGN})
    if(NOT EXISTS ${OUT_DIR}/${f})
      message(FATAL_ERROR "the session did not write ${f}")
    endif()
  endforeach()
endfunction()

# kinevo_check_screenshot(NAME.png): the session printed NAME.png's
# screenshot line, and the picture is 1280x720 with the selection colour
# where the selected joint projects (ui_screenshot_check).
function(kinevo_check_screenshot name)
  string(REPLACE "." "[.]" pattern "${name}")
  if(NOT session_stdout MATCHES "screenshot ${pattern} 1280x720 selected_pixel (-?[0-9.]+) (-?[0-9.]+)")
    message(FATAL_ERROR "no 1280x720 screenshot line for ${name} in:\n${session_stdout}")
  endif()
  execute_process(COMMAND ${CHECK} ${OUT_DIR}/${name} 1280 720 ${CMAKE_MATCH_1} ${CMAKE_MATCH_2}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the screenshot check of ${name} failed")
  endif()
endfunction()

# kinevo_expect_script_error(NAME TEXT REGEX): a script NAME holding TEXT must
# make kinevo exit non-zero with REGEX in its error output.
function(kinevo_expect_script_error name text regex)
  file(WRITE ${OUT_DIR}/${name} "${text}")
  kinevo_session(${OUT_DIR}/${name} FAIL)
  if(NOT session_stderr MATCHES "${regex}")
    message(FATAL_ERROR "${name} must fail with '${regex}'; got:\n${session_stderr}")
  endif()
endfunction()
