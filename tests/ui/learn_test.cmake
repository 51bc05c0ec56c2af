# ui.learn: runs tests/ui/learn.script with `kinevo --script` under Xvfb:
# clip labels typed and picked in the inspector, the classifier trained from
# the Learn panel on its background job, a clip classified as its label,
# undo / redo of the training, save and reopen; then checks the saved file
# holds the labels and the model, and that the new assertions fail with
# messages naming what is wrong.
# Last, `kinevo-cli train` on the saved project must write the very model
# the panel trained (same clips, same seed), byte for byte.
# Variables: KINEVO, KINEVO_CLI, PROJECT, SCRIPT, OUT_DIR.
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
execute_process(
  COMMAND ${KINEVO_CLI} train ${OUT_DIR}/learn.kinevo --character humanoid -o ${OUT_DIR}/cli_model.json --quiet
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "kinevo-cli train on the saved project failed:\n${out}\n${err}")
endif()
file(READ ${OUT_DIR}/cli_model.json cli_model)
string(FIND "${saved}" "\"classifier\": ${cli_model}" at)
if(at LESS 0)
  message(FATAL_ERROR "kinevo-cli train made another model than the Learn panel from the same project")
endif()
kinevo_expect_script_error(
  no_model.script "assert_extension classifier 1\n"
  "no_model.script:1: assert_extension classifier: the project has no \"classifier\" extension")
kinevo_expect_script_error(
  wrong_label.script "assert_clip_label walk kick\n"
  "wrong_label.script:1: assert_clip_label walk: '', expected 'kick'")
