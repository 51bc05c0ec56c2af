# ui.modifiers: runs tests/ui/modifiers.script with `kinevo --script` under
# Xvfb: a noise modifier added to a curve from the curve editor's Modifiers
# section, dragged louder, baked to keys and undone, with assertions on the
# curve's values in the script. Variables: KINEVO, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(modifiers.png baked.png metrics.png springs.png)
