# Google Benchmark programs, one per *_bench.cpp. Run with `make bench`.
find_package(benchmark REQUIRED)
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(NOT TARGET kinevo_ui)
  list(FILTER benches EXCLUDE REGEX "editor_frame_bench")  # needs the editor
endif()
if(NOT TARGET kinevo_editor OR NOT TARGET kinevo_session)
  list(FILTER benches EXCLUDE REGEX "learn_panel_bench")  # needs the headless editor
  list(FILTER benches EXCLUDE REGEX "pad_bench")
endif()
if(NOT TARGET kinevo_editor)
  list(FILTER benches EXCLUDE REGEX "view_overlays_bench")  # needs the headless editor
endif()
foreach(src ${benches})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE kinevo_core kinevo_assets benchmark::benchmark)
endforeach()

# ga_bench: kinevo's GA beside GAlib (libga-dev) on the same problem.
if(TARGET kinevo_evolve AND TARGET ga_bench)
  target_link_libraries(ga_bench PRIVATE kinevo_evolve)
  find_path(KINEVO_GALIB_INCLUDE ga/GASimpleGA.h)
  find_library(KINEVO_GALIB ga)
  if(KINEVO_GALIB_INCLUDE AND KINEVO_GALIB)
    target_include_directories(ga_bench SYSTEM PRIVATE ${KINEVO_GALIB_INCLUDE})
    target_link_libraries(ga_bench PRIVATE ${KINEVO_GALIB})
    target_compile_definitions(ga_bench PRIVATE KINEVO_HAVE_GALIB)
  else()
    message(STATUS "GAlib (libga-dev) not found: ga_bench runs without its peer")
  endif()
endif()

# view_overlays_bench: the View menu's onion skin and motion paths (ui/view/).
if(TARGET view_overlays_bench)
  target_link_libraries(view_overlays_bench PRIVATE kinevo_editor)
endif()

# learn_panel_bench: the Learn panel's training and its UI-thread costs.
if(TARGET learn_panel_bench)
  target_link_libraries(learn_panel_bench PRIVATE kinevo_editor kinevo_session)
  target_compile_definitions(learn_panel_bench PRIVATE KINEVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# pad_bench: the draw-ahead pad's step and prediction per frame (ui/pad/).
if(TARGET pad_bench)
  target_link_libraries(pad_bench PRIVATE kinevo_editor)
endif()

# evolve_session_bench: a generation with the classifier term on, which
# the session layer plugs into evolve (issue 11's bench).
if(TARGET kinevo_session AND TARGET evolve_session_bench)
  target_link_libraries(evolve_session_bench PRIVATE kinevo_session)
elseif(TARGET evolve_session_bench)
  set_target_properties(evolve_session_bench PROPERTIES EXCLUDE_FROM_ALL TRUE)
endif()

# fft_bench / mlp_bench: learn/'s KissFFT features beside FFTW (libfftw3-dev)
# and its MLP training beside FANN (libfann-dev).
if(TARGET kinevo_learn)
  find_package(PkgConfig REQUIRED)
  if(TARGET fft_bench)
    pkg_check_modules(KINEVO_FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
    target_link_libraries(fft_bench PRIVATE kinevo_learn PkgConfig::KINEVO_FFTW3F)
  endif()
  # mogen_bench: the MoGen step at N = 50 after an hour, beside nearest-neighbour matching.
  if(TARGET mogen_bench)
    target_link_libraries(mogen_bench PRIVATE kinevo_learn)
  endif()
  if(TARGET mlp_bench)
    pkg_check_modules(KINEVO_FANN REQUIRED IMPORTED_TARGET fann)
    target_link_libraries(mlp_bench PRIVATE kinevo_learn PkgConfig::KINEVO_FANN)
  endif()
endif()

# capture_bench: the demo with the CMU jump (tests/data) and an hour of
# capture: load, save and the autosave's copy (issue 17).
if(TARGET capture_bench)
  target_compile_definitions(capture_bench PRIVATE KINEVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# io_bench: reads the CMU capture from tests/data; Assimp (libassimp-dev) is
# the peer for BVH import when installed.
if(TARGET io_bench)
  target_compile_definitions(io_bench PRIVATE KINEVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  find_package(assimp QUIET)
  if(assimp_FOUND)
    target_link_libraries(io_bench PRIVATE assimp::assimp)
    target_compile_definitions(io_bench PRIVATE KINEVO_HAVE_ASSIMP)
  else()
    message(STATUS "Assimp (libassimp-dev) not found: io_bench runs without its BVH peer")
  endif()
endif()

# editor_frame_bench: the editor's frame time beside Dear ImGui's own
# example_glfw_vulkan, compiled from the Debian package's examples/ (not
# copied) with main renamed and glfwWindowShouldClose redirected to the
# bench's frame-timing shim; IMGUI_UNLIMITED_FRAME_RATE: no vsync wait.
if(TARGET editor_frame_bench)
  add_library(imgui_example_glfw_vulkan OBJECT
              /usr/share/doc/libimgui-dev/examples/example_glfw_vulkan/main.cpp)
  target_compile_definitions(imgui_example_glfw_vulkan PRIVATE main=ImGuiExampleMain
                             glfwWindowShouldClose=KinevoExampleWindowShouldClose
                             IMGUI_UNLIMITED_FRAME_RATE)
  target_compile_options(imgui_example_glfw_vulkan PRIVATE -w)
  target_link_libraries(imgui_example_glfw_vulkan PRIVATE kinevo_ui)
  target_link_libraries(editor_frame_bench PRIVATE kinevo_editor_main imgui_example_glfw_vulkan
                        nlohmann_json::nlohmann_json)
  target_compile_definitions(editor_frame_bench PRIVATE KINEVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# segments_bench: a 60 s capture labelled over time (learn/classifier/segments).
if(TARGET segments_bench)
  if(TARGET kinevo_learn)
    target_link_libraries(segments_bench PRIVATE kinevo_learn)
    target_compile_definitions(segments_bench PRIVATE KINEVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  else()
    set_target_properties(segments_bench PROPERTIES EXCLUDE_FROM_ALL TRUE)
  endif()
endif()
