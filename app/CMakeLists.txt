# Executables. kinevo-import: reads a file with the importers in a process
# of its own (core/io/import_worker.h); kinevo-cli and kinevo run it for
# Assimp's formats and find it beside themselves, so they depend on it.
add_executable(kinevo-import import/main.cpp)
target_include_directories(kinevo-import PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(kinevo-import PRIVATE kinevo_core)
# kinevo-cli: the headless command line (info, export, evolve,
# train, render, ...). kinevo: the editor, once ui/ exists.
add_executable(kinevo-cli cli/main.cpp cli/direct_command.cpp cli/evolve_command.cpp
                          cli/evolve_experiments_command.cpp cli/io_commands.cpp
                          cli/metrics_command.cpp cli/mogen_command.cpp cli/train_command.cpp)
target_include_directories(kinevo-cli PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(kinevo-cli PRIVATE kinevo_core kinevo_assets kinevo_evolve kinevo_learn
                      kinevo_session nlohmann_json::nlohmann_json)
add_dependencies(kinevo-cli kinevo-import)
# kinevo-cli render draws with kinevo_ui's offscreen renderer when ui/ is built.
if(TARGET kinevo_ui)
  target_sources(kinevo-cli PRIVATE cli/render_command.cpp)
  target_link_libraries(kinevo-cli PRIVATE kinevo_ui)
  target_compile_definitions(kinevo-cli PRIVATE KINEVO_HAVE_UI)
endif()
# The editor: run_editor.cpp wires the GLFW backend and the Vulkan renderer
# to ui's Editor and owns the main loop; it is a library so that
# bench/editor_frame_bench.cpp runs the same loop.
if(TARGET kinevo_ui)
  add_library(kinevo_editor_main STATIC editor/run_editor.cpp)
  target_include_directories(kinevo_editor_main PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(kinevo_editor_main PUBLIC kinevo_ui)
  add_executable(kinevo editor/main.cpp)
  target_link_libraries(kinevo PRIVATE kinevo_editor_main)
  add_dependencies(kinevo kinevo-import)
endif()
