cmake_minimum_required(VERSION 3.25)
project(Kinevo VERSION 0.1.0 LANGUAGES C CXX)

# Kinevo: desktop animation authoring. One library target per module; the
# dependency direction is app -> ui -> session -> (evolve | learn) -> core
# (DESIGN §2).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(KINEVO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KINEVO_BUILD_TESTS "Build the unit tests" ON)
option(KINEVO_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(KINEVO_BUILD_EDITOR "Build ui/ and the kinevo editor (needs GLFW, Vulkan, ImGui)" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(KINEVO_SANITIZE)
  # -O1 with line tables only (-g1), after the build type's flags so they
  # win: the level ASan's documentation recommends, reports still give
  # file:line, and the sanitizer tree compiles in about half the CPU time of
  # -O2 -g (mlp.cpp: 44 s against 81 s; the tree was 30 of CI's minutes).
  add_compile_options(-O1 -g1)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)

# GLM: radians everywhere, no deprecated degree APIs, quaternion xyzw layout
# stays GLM's default (w first in the constructor).
add_compile_definitions(GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL)

add_subdirectory(core)
foreach(module learn evolve)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
# The session layer: above evolve and learn, below ui and app.
if(TARGET kinevo_evolve AND TARGET kinevo_learn)
  add_subdirectory(session)
endif()
if(KINEVO_BUILD_EDITOR AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ui/CMakeLists.txt)
  add_subdirectory(ui)
endif()
add_subdirectory(assets)
add_subdirectory(app)

if(KINEVO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KINEVO_BUILD_BENCH AND NOT KINEVO_SANITIZE)
  add_subdirectory(bench)
endif()
