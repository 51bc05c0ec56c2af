# ui.start_screen: the start screen and the outliner in the real window under
# Xvfb. tests/ui/start_screen.script starts kinevo with no project and a
# preferences file holding two recent files (the second missing): the start
# screen stays hidden until the script asks, Esc and a click outside close
# it, the missing file opens nothing, "Don't show at start" is saved, "Open
# the demo project" loads the demo; then outliner clicks select props and
# joints, a viewport pick scrolls the outliner to it, and the context menu
# frames a prop. Then --start-screen shows it in a scripted run at once.
# Variables: KINEVO, DEMO, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
set(PROJECT "")  # no project on the command line
set(prefs ${OUT_DIR}/preferences.json)
file(WRITE ${prefs}
     "{\"version\": 1, \"recent\": [\"${DEMO}\", \"${OUT_DIR}/lost/old_walk.kinevo\"]}\n")
kinevo_session(${SCRIPT} PASS --preferences ${prefs})
kinevo_expect_files(start_screen.png outliner_prop.png)
file(READ ${prefs} prefs_text)
if(NOT prefs_text MATCHES "\"show_start_screen\": false")
  message(FATAL_ERROR "\"Don't show at start\" was not saved:\n${prefs_text}")
endif()
if(NOT prefs_text MATCHES "old_walk.kinevo")
  message(FATAL_ERROR "the missing recent file was dropped from the list:\n${prefs_text}")
endif()

# --start-screen: up from the first frame of a scripted run, even with the
# preference off (the file above now says so); Esc closes it.
file(WRITE ${OUT_DIR}/flag.script
     "assert_start_screen 1\nassert_anchor start:demo\npress escape\nwait 1\n"
     "assert_start_screen 0\n")
kinevo_session(${OUT_DIR}/flag.script PASS --preferences ${prefs} --start-screen)
