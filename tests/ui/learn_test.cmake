# ui.learn: runs tests/ui/learn.script with `kinevo --script` under Xvfb:
# clip labels typed and picked in the inspector, the classifier trained from
# the Learn panel on its background job, a clip classified as its label,
# undo / redo of the training, save and reopen; then checks the saved file
# holds the labels and the model, and that the new assertions fail with
# messages naming what is wrong.
# Variables: KINEVO, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(learn.kinevo learn_panel.png)
file(READ ${OUT_DIR}/learn.kinevo saved)
foreach(pattern "\"label\": \"walk\"" "\"label\": \"kick\"" "\"label\": \"jump\""
                "\"extensions\"" "\"classifier\": {" "kinevo-motion-classifier")
  string(FIND "${saved}" "${pattern}" at)
  if(at LESS 0)
    message(FATAL_ERROR "learn.kinevo does not hold ${pattern}")
  endif()
endforeach()
kinevo_expect_script_error(
  no_model.script "assert_extension classifier 1\n"
  "no_model.script:1: assert_extension classifier: the project has no \"classifier\" extension")
kinevo_expect_script_error(
  wrong_label.script "assert_clip_label walk kick\n"
  "wrong_label.script:1: assert_clip_label walk: '', expected 'kick'")
