# ui.evolve: runs tests/ui/evolve.script with `kinevo --script` under Xvfb:
# the kick-a-raised-box experiment set up by clicks in the Evolve workspace,
# five generations ranked with number keys and drags, the winner kept as a
# clip (undo removes it), then save and reopen restore the session. Checks
# that both screenshots were written at the window's size.
# Variables: KINEVO, CHECK, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(evolve_setup.png evolve_panel.png evolve_session.kinevo)
foreach(name evolve_setup.png evolve_panel.png)
  string(REPLACE "." "[.]" pattern "${name}")
  if(NOT session_stdout MATCHES "screenshot ${pattern} 1280x720")
    message(FATAL_ERROR "no 1280x720 screenshot line for ${name} in:\n${session_stdout}")
  endif()
endforeach()
