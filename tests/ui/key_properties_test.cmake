# ui.key_properties: runs tests/ui/key_properties.script with `kinevo --script`
# under Xvfb: keys selected by clicking in the curve editor, a frame and
# values typed into the inspector's Key section (an occupied frame refused),
# a value set on two keys at once, handle types from the V menu, the
# right-click menu and the inspector, undo / redo, save and reopen, with
# assertions in the script; then checks the saved file holds the handle
# types and that the new assertions fail with messages naming what is wrong.
# Variables: KINEVO, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(key_properties.kinevo key_properties.png)
file(READ ${OUT_DIR}/key_properties.kinevo saved)
foreach(pattern "\"left_type\": \"free\"" "\"right_type\": \"vector\"" "\"left_type\": \"auto\"")
  if(NOT saved MATCHES "${pattern}")
    message(FATAL_ERROR "key_properties.kinevo does not hold ${pattern}")
  endif()
endforeach()
kinevo_expect_script_error(
  wrong_value.script "clip walk\nselect l_elbow\nassert_key_value l_elbow.rx 0 99\n"
  "wrong_value.script:3: assert_key_value l_elbow.rx 0: -?[0-9.]+, expected 99")
kinevo_expect_script_error(
  wrong_type.script "clip walk\nselect l_elbow\nassert_handle_type l_elbow.rx 0 left vector\n"
  "wrong_type.script:3: assert_handle_type l_elbow.rx 0: auto_clamped / auto_clamped, expected left vector")
kinevo_expect_script_error(
  no_key.script "clip walk\nselect l_elbow\nassert_key_value l_elbow.rx 42 0\n"
  "no_key.script:3: assert_key_value l_elbow.rx: no key 42 \\(the channel has 9 keys\\)")
