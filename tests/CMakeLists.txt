# One GoogleTest executable per *_test.cpp, grouped by module folder, so a
# test file names its behaviour and builds on its own. Tests mirror the source
# tree (tests/core/curve/curve_test.cpp tests core/curve/curve.cpp), so the
# files of a module are found in its subfolders too.
find_package(GTest REQUIRED)
include(GoogleTest)

set(KINEVO_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# How every test file is compiled, shared by the test executables and the
# precompiled header below (a header is only reused by a target compiled the
# same way). The test sources themselves are built at -O1 in every tree: they
# are a third of the build's compile time (gtest's macros expand to a lot of
# code the optimiser works on), while what they test, the libraries, keeps
# the tree's own optimisation; timing is measured in bench/, never in tests.
function(kinevo_test_compile_settings target)
  target_link_libraries(${target} PRIVATE GTest::gtest)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # support/
  target_compile_definitions(${target} PRIVATE
    KINEVO_TEST_DATA_DIR="${KINEVO_TEST_DATA_DIR}"
    KINEVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    KINEVO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_compile_options(${target} PRIVATE -O1)
endfunction()

# One precompiled header for every test executable: GoogleTest, GLM and the
# standard headers most test files include. Parsing gtest.h alone costs about
# a CPU-second a file, times ~160 files in each of the three trees.
add_library(kinevo_test_pch OBJECT support/test_pch.cpp)
kinevo_test_compile_settings(kinevo_test_pch)
target_precompile_headers(kinevo_test_pch PRIVATE
  <gtest/gtest.h> <algorithm> <cmath> <filesystem> <functional> <memory> <optional>
  <string> <vector> <glm/glm.hpp> <glm/gtc/quaternion.hpp>)

# kinevo_add_test(MODULE SRC LIBS): one test executable MODULE_NAME.
function(kinevo_add_test module src libs)
  get_filename_component(name ${src} NAME_WE)
  set(target ${module}_${name})
  add_executable(${target} ${src})
  target_link_libraries(${target} PRIVATE ${libs} GTest::gtest GTest::gtest_main)
  kinevo_test_compile_settings(${target})
  target_precompile_headers(${target} REUSE_FROM kinevo_test_pch)
  # *_slow_test.cpp: one ctest entry for the whole file, also labelled
  # `slow`, which the sanitizer run skips.
  if(name MATCHES "_slow_test$")
    add_test(NAME ${module}.${name} COMMAND ${target})
    set_tests_properties(${module}.${name} PROPERTIES LABELS "${module};slow" TIMEOUT 600)
  else()
    gtest_discover_tests(${target} TEST_PREFIX "${module}." DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${module})
  endif()
endfunction()

# kinevo_add_tests(MODULE LIBS [EXCLUDE FILE...]): every *_test.cpp under
# tests/MODULE/ except the named files (paths relative to tests/MODULE/).
function(kinevo_add_tests module libs)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "EXCLUDE")
  file(GLOB_RECURSE tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  foreach(skip ${arg_EXCLUDE})
    list(REMOVE_ITEM tests ${CMAKE_CURRENT_SOURCE_DIR}/${module}/${skip})
  endforeach()
  foreach(src ${tests})
    kinevo_add_test(${module} ${src} "${libs}")
  endforeach()
endfunction()

kinevo_add_tests(core kinevo_core)
# The Assimp importer's test checks its FK against Assimp's own node
# transforms, so it reads the files through Assimp too.
find_package(assimp REQUIRED)
target_link_libraries(core_assimp_import_test PRIVATE assimp::assimp)
# ... and runs kinevo-import, the worker the applications read Assimp's formats with.
add_dependencies(core_assimp_import_test kinevo-import)
if(TARGET kinevo_assets)
  kinevo_add_tests(assets "kinevo_core;kinevo_assets")
endif()
if(TARGET kinevo_learn)
  kinevo_add_tests(learn "kinevo_core;kinevo_learn")
endif()
if(TARGET kinevo_evolve)
  kinevo_add_tests(evolve "kinevo_core;kinevo_evolve")
endif()
if(TARGET kinevo_session)
  kinevo_add_tests(session "kinevo_core;kinevo_assets;kinevo_evolve;kinevo_learn;kinevo_session")
endif()

# The fuzz targets' inputs in the normal suite (label `fuzz`, so also under
# ASan + UBSan): each target's LLVMFuzzerTestOneInput, built with the project's
# compiler and driven by fuzz/replay_main.cpp, reads every input that ever
# crashed it (fuzz/regressions/<target>/) and its committed corpus
# (fuzz/corpus/<target>/). tests/fuzz/build_fuzzers.sh builds the same sources
# as libFuzzer targets; docs/FUZZING.md.
# kinevo_add_fuzz_replay(TARGET LIBS): the test fuzz.TARGET.
function(kinevo_add_fuzz_replay target libs)
  set(exe fuzz_replay_${target})
  add_executable(${exe} fuzz/${target}.cpp fuzz/replay_main.cpp)
  target_link_libraries(${exe} PRIVATE ${libs})
  target_compile_definitions(${exe} PRIVATE
    KINEVO_FUZZ_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/data")
  add_test(NAME fuzz.${target}
           COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${target}
                   ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target})
  set_tests_properties(fuzz.${target} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()
foreach(target gltf_fuzz glb_fuzz bvh_fuzz project_fuzz joint_map_fuzz assimp_fuzz)
  kinevo_add_fuzz_replay(${target} kinevo_core)
endforeach()
if(TARGET kinevo_learn)
  foreach(target classifier_fuzz dataset_fuzz mogen_memory_fuzz)
    kinevo_add_fuzz_replay(${target} "kinevo_core;kinevo_learn")
  endforeach()
endif()
if(TARGET kinevo_session)
  kinevo_add_fuzz_replay(evolution_fuzz "kinevo_core;kinevo_session")
  kinevo_add_fuzz_replay(evolve_config_fuzz "kinevo_core;kinevo_session")
endif()
if(TARGET kinevo_editor)
  kinevo_add_fuzz_replay(preferences_fuzz "kinevo_core;kinevo_editor")
endif()

# The module include rules of DESIGN §2.
add_test(NAME tools.include_rules
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/include_rules.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.include_rules PROPERTIES LABELS tools)

# The editor: unit tests of its scene geometry; a screenshot under Xvfb,
# checked for size, content and the selection colour where the selected joint
# projects; a scripted session.
# The headless editor (kinevo_editor): built and run wherever core is, also
# in scripts/test.sh's stage without the window stack (label `editor`).
if(TARGET kinevo_editor)
  kinevo_add_tests(editor "kinevo_core;kinevo_editor")
endif()

if(TARGET kinevo_ui AND TARGET kinevo)
  kinevo_add_tests(ui "kinevo_core;kinevo_ui")
  add_executable(ui_screenshot_check ui/screenshot_check.cpp)
  target_link_libraries(ui_screenshot_check PRIVATE kinevo_ui)
  add_test(NAME ui.screenshot
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo> -DCHECK=$<TARGET_FILE:ui_screenshot_check>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_screenshots -DEXPECT_PRESENT=x11-shm
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/screenshot_test.cmake)
  set_tests_properties(ui.screenshot PROPERTIES LABELS ui TIMEOUT 300)
  # The same screenshot through the Vulkan swapchain: on lavapipe the editor
  # presents through X11 shared memory by default, so the swapchain path
  # (every GPU's) is kept under test here.
  add_test(NAME ui.screenshot_swapchain
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo> -DCHECK=$<TARGET_FILE:ui_screenshot_check>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_screenshots_swapchain
                   "-DEXPECT_PRESENT=mailbox|immediate|fifo"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/screenshot_test.cmake)
  set_tests_properties(ui.screenshot_swapchain PROPERTIES LABELS ui TIMEOUT 300
                       ENVIRONMENT KINEVO_PRESENT=swapchain)
  # The X11 shared-memory presenter against Xvfb: what it puts is what the
  # server shows.
  find_program(KINEVO_XVFB_RUN xvfb-run REQUIRED)
  add_executable(ui_x11_shm_present_check ui/x11_shm_present_check.cpp)
  target_link_libraries(ui_x11_shm_present_check PRIVATE kinevo_ui GTest::gtest GTest::gtest_main)
  add_test(NAME ui.x11_shm_present
           COMMAND ${KINEVO_XVFB_RUN} -a -s "-screen 0 320x240x24" $<TARGET_FILE:ui_x11_shm_present_check>)
  set_tests_properties(ui.x11_shm_present PROPERTIES LABELS ui TIMEOUT 120)
  # A scripted session in the real window: keying, undo/redo, save/reload.
  add_test(NAME ui.script
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo> -DCHECK=$<TARGET_FILE:ui_screenshot_check>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/keying.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_script
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/script_test.cmake)
  set_tests_properties(ui.script PROPERTIES LABELS ui TIMEOUT 300)
  # Files: the file dialog, import / export, Save changes?, Open Recent, and
  # crash recovery (a SIGKILLed session, then Recover / Discard).
  add_test(NAME ui.files
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DBVH=${KINEVO_TEST_DATA_DIR}/bvh/cmu/cmu_02_01_walk.bvh
                   -DSCRIPTS=${CMAKE_CURRENT_SOURCE_DIR}/ui
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_files
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/files_test.cmake)
  set_tests_properties(ui.files PROPERTIES LABELS ui TIMEOUT 400)
  # The curve editor driven by clicks and keys: easing, undo/redo, drag, save/reopen.
  add_test(NAME ui.easing
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/easing.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_easing
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/easing_test.cmake)
  set_tests_properties(ui.easing PROPERTIES LABELS ui TIMEOUT 300)
  # Curve modifiers in the curve editor: add noise, drag it louder, bake, undo.
  add_test(NAME ui.modifiers
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/modifiers.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_modifiers
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/modifiers_test.cmake)
  set_tests_properties(ui.modifiers PROPERTIES LABELS ui TIMEOUT 300)
  # The inspector's Key section and handle types (V): typed frame / value, undo, save/reopen.
  add_test(NAME ui.key_properties
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/key_properties.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_key_properties
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/key_properties_test.cmake)
  set_tests_properties(ui.key_properties PROPERTIES LABELS ui TIMEOUT 300)
  # The viewport's rotate gizmo and IK drag, driven through published anchors.
  add_test(NAME ui.gizmo
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo> -DCHECK=$<TARGET_FILE:ui_screenshot_check>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/gizmo.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_gizmo
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/gizmo_script.cmake)
  set_tests_properties(ui.gizmo PROPERTIES LABELS ui TIMEOUT 300)
  # The dope sheet driven by clicks and drags: box-select, move, copy / paste, delete, undo.
  add_test(NAME ui.dope_sheet
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo> -DCHECK=$<TARGET_FILE:ui_screenshot_check>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/dope_sheet.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_dope_sheet
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/dope_sheet_script.cmake)
  set_tests_properties(ui.dope_sheet PROPERTIES LABELS ui TIMEOUT 300)
  # The Evolve workspace by clicks: set up, rank five generations, keep, undo,
  # save and reopen (tests/ui/evolve.script).
  add_test(NAME ui.evolve
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo> -DCHECK=$<TARGET_FILE:ui_screenshot_check>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/evolve.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_evolve
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/evolve_script.cmake)
  set_tests_properties(ui.evolve PROPERTIES LABELS ui TIMEOUT 300)
  # The MoGen mode: train on the walk, supervise (the hips driven by the clip,
  # then by a gizmo drag), take over and give back, autopilot, record, undo
  # (tests/ui/mogen.script).
  add_test(NAME ui.mogen
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo> -DCHECK=$<TARGET_FILE:ui_screenshot_check>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/mogen.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_mogen
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/mogen_script.cmake)
  set_tests_properties(ui.mogen PROPERTIES LABELS ui TIMEOUT 300)
  # Onion skinning and motion paths from the View menu (tests/ui/onion.script).
  add_test(NAME ui.onion
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo> -DCHECK=$<TARGET_FILE:ui_screenshot_check>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/onion.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_onion
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/onion_test.cmake)
  set_tests_properties(ui.onion PROPERTIES LABELS ui TIMEOUT 300)
  # The start screen (no project on the command line) and outliner selection.
  add_test(NAME ui.start_screen
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo>
                   -DDEMO=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/start_screen.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_start_screen
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/start_screen_test.cmake)
  set_tests_properties(ui.start_screen PROPERTIES LABELS ui TIMEOUT 300)
  # Render > Render Animation... and F12: the dialog by clicks, the background job, the frames.
  add_test(NAME ui.render
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo> -DCHECK=$<TARGET_FILE:ui_screenshot_check>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/render.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_render
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/render_test.cmake)
  set_tests_properties(ui.render PROPERTIES LABELS ui TIMEOUT 300)
  # Learn > Classifier...: labels typed in the inspector, training from the panel, undo, reopen.
  add_test(NAME ui.learn
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo> -DKINEVO_CLI=$<TARGET_FILE:kinevo-cli>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/learn.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_learn
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/learn_test.cmake)
  set_tests_properties(ui.learn PROPERTIES LABELS ui TIMEOUT 300)
  # The timeline's label track: a capture's recognised ranges under the classifier.
  add_test(NAME ui.label_track
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo> -DKINEVO_CLI=$<TARGET_FILE:kinevo-cli>
                   -DDEMO=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DCAPTURE=${KINEVO_TEST_DATA_DIR}/bvh/cmu/cmu-max_131_01_start_walk_stop.bvh
                   -DMODEL=${KINEVO_TEST_DATA_DIR}/captures/standard_model.json
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/label_track.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_label_track
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/label_track_test.cmake)
  set_tests_properties(ui.label_track PROPERTIES LABELS ui TIMEOUT 300)
  # Evolve > Teach classifier...: the ranked tiles become labelled clips and train the classifier.
  add_test(NAME ui.teach
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/teach.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_teach
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/teach_test.cmake)
  set_tests_properties(ui.teach PROPERTIES LABELS ui TIMEOUT 300)
  # Window > Draw-ahead pad...: a shape drawn by drags, the draw-ahead, the autopilot.
  add_test(NAME ui.pad
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/pad.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_pad
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/pad_test.cmake)
  set_tests_properties(ui.pad PROPERTIES LABELS ui TIMEOUT 300)
  # The Direct window (ui/panels/direct_panel.h) on the figure 6 scenario.
  add_test(NAME ui.direct
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/direct/figure6.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/direct.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_direct
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/direct_test.cmake)
  set_tests_properties(ui.direct PROPERTIES LABELS ui TIMEOUT 300)
  # The Rules window (ui/panels/rules_panel.h): Life and L-system bakes.
  add_test(NAME ui.rules
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/rules.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_rules
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/rules_test.cmake)
  set_tests_properties(ui.rules PROPERTIES LABELS ui TIMEOUT 300)
  # The Crowd window (ui/panels/crowd_panel.h): 1,000 agents made, played, undone.
  add_test(NAME ui.crowd
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/crowd.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_crowd
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/crowd_test.cmake)
  set_tests_properties(ui.crowd PROPERTIES LABELS ui TIMEOUT 300)
  # The blend-space window (ui/panels/blend_panel.h): new space, bake, undo.
  add_test(NAME ui.blend
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/blend.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_blend
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/blend_test.cmake)
  set_tests_properties(ui.blend PROPERTIES LABELS ui TIMEOUT 300)
  # The pad's pen drives the right hand; a gamepad's stick the hips path under MoGen.
  add_test(NAME ui.pad_drive
           COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo>
                   -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/pad_drive.script
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/ui_pad_drive
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/pad_drive_test.cmake)
  set_tests_properties(ui.pad_drive PROPERTIES LABELS ui TIMEOUT 300)
  # The editor monkey (ui/script/monkey.h): random input with the editor's
  # invariants checked after every step, then undo back to the opened project.
  # Short runs here; `make monkey STEPS=N SEED=S` runs a long one.
  function(kinevo_add_monkey_test name seed steps repeat)
    add_test(NAME ${name}
             COMMAND ${CMAKE_COMMAND} -DKINEVO=$<TARGET_FILE:kinevo>
                     -DPROJECT=${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                     -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/ui/monkey.script
                     -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name} -DSEED=${seed} -DSTEPS=${steps}
                     -DREPEAT=${repeat} -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/monkey_test.cmake)
    set_tests_properties(${name} PROPERTIES LABELS ui TIMEOUT 900)
  endfunction()
  kinevo_add_monkey_test(ui.monkey 1 300 0)
  # A seed replays its run: two runs of seed 5 end in the same project.
  kinevo_add_monkey_test(ui.monkey_replay 5 100 1)
endif()

# kinevo-cli render, headless (no Xvfb): frames written, errors that name what is wrong.
if(TARGET kinevo_ui AND TARGET kinevo-cli)
  add_test(NAME ui.render_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ui/render_cli_test.sh $<TARGET_FILE:kinevo-cli>
                   ${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo ${CMAKE_CURRENT_BINARY_DIR}/render_cli)
  set_tests_properties(ui.render_cli PROPERTIES LABELS ui TIMEOUT 120)
endif()

# kinevo-cli evolve end to end: a tiny GA run on the demo project whose output
# must load and hold the evolved clips; a bad config must name its JSON path.
if(TARGET kinevo-cli AND TARGET kinevo_evolve AND TARGET kinevo_learn)
  add_executable(make_classifier tools/make_classifier.cpp)
  target_link_libraries(make_classifier PRIVATE kinevo_core kinevo_learn)
  add_test(NAME tools.evolve_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/evolve_cli.sh $<TARGET_FILE:kinevo-cli>
                   ${PROJECT_SOURCE_DIR}/assets/demo/demo.kinevo
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/evolve/tiny_evolve.json
                   ${CMAKE_CURRENT_BINARY_DIR}/evolve_cli $<TARGET_FILE:make_classifier>)
  set_tests_properties(tools.evolve_cli PROPERTIES LABELS tools TIMEOUT 120)
  # kinevo-cli mogen train / complete / eval end to end on the CMU walk.
  add_test(NAME tools.mogen_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/mogen_cli.sh $<TARGET_FILE:kinevo-cli>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mogen_cli)
  set_tests_properties(tools.mogen_cli PROPERTIES LABELS tools TIMEOUT 300)
  # kinevo-cli train / classify end to end on the bundled dataset.
  add_test(NAME tools.train_classify_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/train_classify_cli.sh $<TARGET_FILE:kinevo-cli>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/train_classify_cli)
  set_tests_properties(tools.train_classify_cli PROPERTIES LABELS "tools;slow" TIMEOUT 300)
  # kinevo-cli train PROJECT.kinevo: the same bytes as the session API (and the Learn panel).
  add_executable(train_project_session tools/train_project_session.cpp)
  target_link_libraries(train_project_session PRIVATE kinevo_session)
  add_test(NAME tools.train_project_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/train_project_cli.sh $<TARGET_FILE:kinevo-cli>
                   $<TARGET_FILE:train_project_session> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/train_project_cli)
  set_tests_properties(tools.train_project_cli PROPERTIES LABELS tools TIMEOUT 300)
endif()

# Every demo clip exported by kinevo-cli passes the Khronos glTF validator
# (npm gltf-validator, installed by scripts/install-deps.sh), and a CMU
# capture imports retargeted onto the humanoid.
add_test(NAME tools.export_validate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/export_validate.sh
                 $<TARGET_FILE:kinevo-cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/export_validate)
set_tests_properties(tools.export_validate PROPERTIES LABELS tools)

# Interop: real glTF clients read the demo export as the project means it.
# Blender 3.4 (Debian's, in background mode) and three.js (GLTFLoader +
# AnimationMixer under Node.js) evaluate every exported clip; every joint's
# world position must match Kinevo's own FK (interop_fk) within 1 mm, with
# one armature / root per character and the clip names kept. A missing
# Blender or node fails with a message pointing at scripts/install-deps.sh.
add_executable(interop_fk interop/interop_fk.cpp)
target_link_libraries(interop_fk PRIVATE kinevo_core)
if(TARGET kinevo-cli)
  add_test(NAME interop.blender
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interop/interop_blender.sh
                   $<TARGET_FILE:kinevo-cli> $<TARGET_FILE:interop_fk> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/interop_blender)
  set_tests_properties(interop.blender PROPERTIES LABELS "interop;slow" TIMEOUT 300)
  add_test(NAME interop.threejs
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interop/interop_threejs.sh
                   $<TARGET_FILE:kinevo-cli> $<TARGET_FILE:interop_fk> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/interop_threejs)
  set_tests_properties(interop.threejs PROPERTIES LABELS "interop;slow" TIMEOUT 300)
endif()
