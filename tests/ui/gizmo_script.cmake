# ui.gizmo: runs tests/ui/gizmo.script with `kinevo --script` under Xvfb (ring
# drags through the gizmo's anchors, limits, an IK drag and Key chain, with
# assertions on values, keys and ring pixels), then checks both screenshots:
# the selected joint (l_upper_arm, then the dragged l_wrist) shows orange
# where it projects.
# Variables: KINEVO, CHECK, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_check_screenshot(gizmo_rotate.png)
kinevo_check_screenshot(gizmo_ik.png)
