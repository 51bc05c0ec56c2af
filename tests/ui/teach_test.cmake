# ui.teach: runs tests/ui/teach.script with `kinevo --script` under Xvfb:
# three Evolve tiles ranked with number keys, Teach classifier... with the
# label "kick" makes them labelled clips and trains the classifier on the
# Learn window's job; undo removes the training, then the clips. Checks that
# both screenshots were written at the window's size.
# Variables: KINEVO, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(teach_popup.png teach_trained.png)
foreach(name teach_popup.png teach_trained.png)
  string(REPLACE "." "[.]" pattern "${name}")
  if(NOT session_stdout MATCHES "screenshot ${pattern} 1280x720")
    message(FATAL_ERROR "no 1280x720 screenshot line for ${name} in:\n${session_stdout}")
  endif()
endforeach()
