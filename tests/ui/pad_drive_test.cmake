# ui.pad_drive: runs tests/ui/pad_drive.script with `kinevo --script` under
# Xvfb: the pad's pen drives the humanoid's right hand onto its IK target;
# in the MoGen workspace a scripted gamepad stick drives the hips path in
# Supervise, the hips turn toward travel, and Record keys the run. Checks
# both screenshots, and that the hand's "reached" value is absent before a
# drive was chosen and the heading assertion fails without a stick (the
# assertions can fail).
# Variables: KINEVO, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(pad_drive_hand.png pad_drive_hips.png)
if(NOT session_stdout MATCHES "mogen record humanoid_mogen: [0-9]+ keys on each of 50 DOFs")
  message(FATAL_ERROR "no record line in:\n${session_stdout}")
endif()
kinevo_expect_script_error(
  no_drive.script
  "wait 2\nclick @menu:Window\nwait 2\nclick @window:pad\nwait 2\ndrag @pad.ring:6 @pad.ring:8 10\nwait 2\nassert_anchor pad.drive.reached\n"
  "no_drive.script:8: no anchor 'pad.drive.reached' on screen")
kinevo_expect_script_error(
  no_stick.script
  "clip walk\nwait 2\nselect hips\nwait 2\nassert_value hips.ry 90 1\n"
  "no_stick.script:5: assert_value hips.ry: .*, expected 90")
