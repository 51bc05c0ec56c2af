# ui.dope_sheet: runs tests/ui/dope_sheet.script with `kinevo --script` under
# Xvfb (box-select, drag, undo / redo, copy / paste, delete in the dope sheet;
# the track view's anchors), then checks its screenshots.
# Variables: KINEVO, CHECK, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(dope_sheet.png tracks.png)
kinevo_check_screenshot(dope_sheet.png)
