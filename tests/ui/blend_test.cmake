# ui.blend: runs tests/ui/blend.script with `kinevo --script` under Xvfb on
# the demo: a blend space made from the walk and the run, the parameter
# typed, the mix baked and its keys asserted, both steps undone. Checks the
# screenshot was written, and that a script asserting the baked clip before
# Bake fails (the assertions can fail).
# Variables: KINEVO, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(blend.png)
kinevo_expect_script_error(
  unbaked.script
  "wait 2\nclick @menu:Window\nwait 2\nclick @window:blend\nwait 2\nassert_clip humanoid_locomotion_1.80\n"
  "unbaked.script:6: ")
