# ui.mogen: runs tests/ui/mogen.script with `kinevo --script` under Xvfb:
# train on the walk, supervise with the hips driven by the playing walk and
# by a gizmo drag, take over a knee and give it back, autopilot, record to a
# clip whose keys are asserted, undo. Checks that both screenshots were
# written at the window's size.
# Variables: KINEVO, CHECK, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(mogen_mode.png mogen_autopilot.png)
foreach(name mogen_mode.png mogen_autopilot.png)
  string(REPLACE "." "[.]" pattern "${name}")
  if(NOT session_stdout MATCHES "screenshot ${pattern} 1280x720")
    message(FATAL_ERROR "no 1280x720 screenshot line for ${name} in:\n${session_stdout}")
  endif()
endforeach()
if(NOT session_stdout MATCHES "mogen record humanoid_mogen: [0-9]+ keys on each of [0-9]+ DOFs")
  message(FATAL_ERROR "no record line in:\n${session_stdout}")
endif()
