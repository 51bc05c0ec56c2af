# One GoogleTest executable per *_test.cpp, grouped by module folder, so a
# test file names its behaviour and builds on its own.
find_package(GTest REQUIRED)
include(GoogleTest)

set(KINEVO_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

function(kinevo_add_tests module libs)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    set(target ${module}_${name})
    add_executable(${target} ${src})
    target_link_libraries(${target} PRIVATE ${libs} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${target} PRIVATE
      KINEVO_TEST_DATA_DIR="${KINEVO_TEST_DATA_DIR}"
      KINEVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      KINEVO_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${target} TEST_PREFIX "${module}." DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${module})
  endforeach()
endfunction()

kinevo_add_tests(core kinevo_core)
if(TARGET kinevo_assets)
  kinevo_add_tests(assets "kinevo_core;kinevo_assets")
endif()
if(TARGET kinevo_learn)
  kinevo_add_tests(learn "kinevo_core;kinevo_learn")
endif()
if(TARGET kinevo_evolve)
  kinevo_add_tests(evolve "kinevo_core;kinevo_evolve")
endif()

# The module include rules of DESIGN §2.
add_test(NAME tools.include_rules
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/include_rules.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.include_rules PROPERTIES LABELS tools)
