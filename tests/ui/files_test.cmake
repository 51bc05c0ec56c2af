# ui.files: the editor's file handling in the real window under Xvfb.
#   1. tests/ui/files.script: import a BVH through the file dialog, export,
#      Save As with the replace question, "Save changes?" on New, Open Recent,
#      the Open dialog's folders; then the files it must have written.
#   2. Crash recovery: crash.script keys a DOF and is SIGKILLed after an
#      autosave (--autosave-seconds 0.2); the next start offers the autosave
#      and recover.script recovers and saves it; after a second crash
#      discard.script discards it. The recovery file must exist after each
#      crash and be gone after the save and the discard.
# Variables: KINEVO, PROJECT, BVH, SCRIPTS (tests/ui), OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR}/takes)
file(COPY_FILE ${PROJECT} ${OUT_DIR}/walk.kinevo)
file(COPY_FILE ${BVH} ${OUT_DIR}/walk02.bvh)
set(PROJECT walk.kinevo)  # the sessions work on the copy
set(prefs ${OUT_DIR}/config/preferences.json)

# run_editor(SCRIPT PASS|FAIL [ARGS...]): FAIL for the sessions that SIGKILL themselves.
function(run_editor script expect)
  kinevo_session(${SCRIPTS}/${script} ${expect} --preferences ${prefs} ${ARGN})
endfunction()

run_editor(files.script PASS)
kinevo_expect_files(walk02.glb walk.kinevo.bak import_dialog.png import_map.png replace.png save_changes.png recent.png)
file(READ ${prefs} prefs_text)
if(NOT prefs_text MATCHES "\"recent\": \\[\n +\"[^\"]*/walk.kinevo\"")
  message(FATAL_ERROR "walk.kinevo is not first in Open Recent:\n${prefs_text}")
endif()
file(READ ${OUT_DIR}/walk.kinevo saved)
if(NOT saved MATCHES "\"walk02\"")
  message(FATAL_ERROR "the saved project lacks the imported clip walk02")
endif()

set(recovery ${OUT_DIR}/walk.recovery.kinevo)
run_editor(crash.script FAIL --autosave-seconds 0.2)
if(NOT EXISTS ${recovery})
  message(FATAL_ERROR "no autosave ${recovery} after the crash")
endif()
run_editor(recover.script PASS)
if(EXISTS ${recovery})
  message(FATAL_ERROR "the autosave outlived the save after recovering")
endif()
if(NOT EXISTS ${OUT_DIR}/recover_offer.png)
  message(FATAL_ERROR "recover.script did not take its screenshot")
endif()

run_editor(crash.script FAIL --autosave-seconds 0.2)
if(NOT EXISTS ${recovery})
  message(FATAL_ERROR "no autosave ${recovery} after the second crash")
endif()
run_editor(discard.script PASS)
if(EXISTS ${recovery})
  message(FATAL_ERROR "Discard left the autosave ${recovery}")
endif()
