# ui.render: Render > Render Animation... and F12 in the real window under
# Xvfb (tests/ui/render.script): the frames the background job must have
# written (and no others), and a screenshot with the Render window over the
# viewport, checked like the other sessions'.
# Variables: KINEVO, CHECK, PROJECT, SCRIPT, OUT_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/session.cmake)
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
file(COPY_FILE ${PROJECT} ${OUT_DIR}/walk.kinevo)
set(PROJECT walk.kinevo)  # relative render patterns start beside the project

kinevo_session(${SCRIPT} PASS)
kinevo_expect_files(out/walk_0000.png out/walk_0001.png out/walk_0002.png out/walk_0010.png
                    render_menu.png render_error.png render_dialog.png render_view.png
                    render_browse.png)
file(GLOB written RELATIVE ${OUT_DIR}/out ${OUT_DIR}/out/*)
list(SORT written)
if(NOT written STREQUAL "walk_0000.png;walk_0001.png;walk_0002.png;walk_0010.png")
  message(FATAL_ERROR "out/ should hold frames 0-2 and 10 only, got: ${written}")
endif()
if(EXISTS ${OUT_DIR}/out/walk.png)
  message(FATAL_ERROR "the refused pattern out/walk.png was rendered anyway")
endif()
kinevo_check_screenshot(render_view.png)
