# The editor in two libraries (docs/EDITOR.md):
#   kinevo_editor  headless: editor state, edits, pose pipeline, gizmo math,
#                  scene mesh, camera framing, autosave policy, preferences,
#                  frame pacing and the keymap. Needs core and JSON only, so it
#                  builds and is tested wherever core builds.
#   kinevo_ui      the window: Dear ImGui panels, the Vulkan renderer, the
#                  GLFW backend, X11 shared-memory present, offscreen capture,
#                  image files (OIIO) and UI scripts. Only this module and app/
#                  may include ImGui, Vulkan or GLFW headers (DESIGN §2). It is
#                  skipped when that stack is missing or KINEVO_BUILD_WINDOW is
#                  OFF.

# Headless files stay where callers already include them from (ui/*.h); the
# folders edit/, pose/, input/, learn/, evolve/, mogen/, view/, pad/ and direct/ are headless as a whole, so new files there
# join the library without a CMake edit.
set(editor_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/autosave.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/camera_framing.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/editor_state.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gizmo.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/outliner_rows.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/preferences.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scene_mesh.cpp)
file(GLOB editor_folder_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/edit/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/pose/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/input/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/learn/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/evolve/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mogen/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/view/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/pad/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/direct/*.cpp)
list(APPEND editor_sources ${editor_folder_sources})
add_library(kinevo_editor STATIC ${editor_sources})
target_include_directories(kinevo_editor PUBLIC ${PROJECT_SOURCE_DIR})
# kinevo_session: the Learn panel's training (ui/learn/) and the Evolve
# workspace (ui/evolve/) drive the session layer; kinevo_learn: the MoGen
# completer (pose/mogen_completer.cpp).
target_link_libraries(kinevo_editor PUBLIC kinevo_core kinevo_session kinevo_learn
                                           nlohmann_json::nlohmann_json)

option(KINEVO_BUILD_WINDOW "Build the editor's window (kinevo_ui, kinevo); OFF: only the headless kinevo_editor" ON)
if(NOT KINEVO_BUILD_WINDOW)
  message(STATUS "kinevo_ui: KINEVO_BUILD_WINDOW is OFF; only the headless kinevo_editor is built")
  return()
endif()

find_package(PkgConfig)
find_package(glfw3 QUIET)
find_package(Vulkan QUIET)
find_package(X11 QUIET)
find_program(KINEVO_GLSLC glslc)
if(PkgConfig_FOUND)
  pkg_check_modules(IMGUI QUIET imgui)
  # pkg-config, not OpenImageIOConfig.cmake: Debian's config names an opencv
  # include directory that need not exist.
  pkg_check_modules(OIIO QUIET OpenImageIO)
endif()
set(KINEVO_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
if(NOT (IMGUI_FOUND AND glfw3_FOUND AND Vulkan_FOUND AND OIIO_FOUND AND KINEVO_GLSLC
        AND X11_FOUND AND X11_Xext_FOUND
        AND EXISTS ${KINEVO_IMGUI_BACKENDS}/imgui_impl_vulkan.cpp))
  message(STATUS "kinevo_ui: ImGui, GLFW, Vulkan, OpenImageIO, Xlib/Xext or glslc missing; the editor is not built")
  return()
endif()

# Shaders compile to SPIR-V as a list of numbers that the renderer #includes,
# so the executable needs no shader files at run time.
set(shader_dir ${CMAKE_CURRENT_BINARY_DIR}/shaders)
set(shader_outputs)
foreach(shader scene.vert scene.frag)
  set(out ${shader_dir}/${shader}.inc)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${shader_dir}
    COMMAND ${KINEVO_GLSLC} -mfmt=num -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${shader}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${shader}
    COMMENT "glslc ${shader}")
  list(APPEND shader_outputs ${out})
endforeach()

# The ImGui backends ship as sources in the Debian package; they are compiled
# from there (not copied) with warnings off since they are not our code.
set(backend_sources ${KINEVO_IMGUI_BACKENDS}/imgui_impl_glfw.cpp
                    ${KINEVO_IMGUI_BACKENDS}/imgui_impl_vulkan.cpp)
set_source_files_properties(${backend_sources} PROPERTIES COMPILE_OPTIONS "-w")

# Every other .cpp under ui/ (panels/, script/, backend/, render/, ...) is
# window-side.
file(GLOB_RECURSE ui_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM ui_sources ${editor_sources})
add_library(kinevo_ui STATIC
  ${ui_sources}
  ${backend_sources}
  ${shader_outputs})
target_include_directories(kinevo_ui PUBLIC ${PROJECT_SOURCE_DIR} ${IMGUI_INCLUDE_DIRS} ${OIIO_INCLUDE_DIRS}
                           /usr/include/imgui/backends
                           PRIVATE ${shader_dir})
# kinevo_assets: File > New starts from the bundled humanoid. kinevo_session:
# File > Import is its undoable import command.
target_link_libraries(kinevo_ui PUBLIC kinevo_editor kinevo_core kinevo_assets kinevo_session glfw Vulkan::Vulkan ${OIIO_LINK_LIBRARIES}
                      ${IMGUI_LINK_LIBRARIES} X11::X11 X11::Xext)
# Vulkan create-info structs are initialised as {sType} and filled field by
# field; the remaining members are zero on purpose.
target_compile_options(kinevo_ui PRIVATE -Wno-missing-field-initializers)
# Sanitizer builds: every program linking kinevo_ui keeps the libraries it
# loads at run time (the Vulkan driver) mapped, so LeakSanitizer still scans
# their globals; see tests/sanitizers/keep_libraries_loaded.cpp.
if(KINEVO_SANITIZE)
  target_sources(kinevo_ui INTERFACE ${PROJECT_SOURCE_DIR}/tests/sanitizers/keep_libraries_loaded.cpp)
endif()
