# ui.label_track: runs tests/ui/label_track.script with `kinevo --script`
# under Xvfb on a project made here: the demo with a CMU capture imported
# onto the humanoid (kinevo-cli import --retarget) and the classifier of
# tests/data/captures/standard_model.json put in its extensions.
# Variables: KINEVO, KINEVO_CLI, DEMO, CAPTURE, MODEL, SCRIPT, OUT_DIR.
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
execute_process(
  COMMAND ${KINEVO_CLI} import ${CAPTURE} --into ${DEMO} --retarget humanoid -o ${OUT_DIR}/imported.kinevo
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "kinevo-cli import failed:\n${out}\n${err}")
endif()
file(READ ${OUT_DIR}/imported.kinevo project)
file(READ ${MODEL} model)
string(JSON project SET "${project}" extensions "{\"classifier\": ${model}}")
file(WRITE ${OUT_DIR}/capture.kinevo "${project}")
set(PROJECT ${OUT_DIR}/capture.kinevo)
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(label_track.png)
