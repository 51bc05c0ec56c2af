# kinevo_core: the animation model. Includes nothing of ui/, evolve/, learn/,
# ImGui or Vulkan (checked by tests/tools/include_rules.sh).
file(GLOB_RECURSE KINEVO_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(kinevo_core STATIC ${KINEVO_CORE_SOURCES})
target_include_directories(kinevo_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kinevo_core PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads)
# FBX / Collada / DirectX import (core/io/assimp): Debian's libassimp-dev,
# private so nothing above core sees Assimp's headers.
find_package(assimp REQUIRED)
target_link_libraries(kinevo_core PRIVATE assimp::assimp)
# The space-time solve of directing (core/direct/spacetime): Debian's
# libeigen3-dev (header only), private so core's headers stay Eigen-free.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(kinevo_core PRIVATE Eigen3::Eigen)
