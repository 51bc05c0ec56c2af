# kinevo_evolve: the genetic algorithm over motion curves (DESIGN §5).
# Depends on core only; never includes learn/ or ui/ (tests/tools/include_rules.sh).
file(GLOB_RECURSE KINEVO_EVOLVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(kinevo_evolve STATIC ${KINEVO_EVOLVE_SOURCES})
target_include_directories(kinevo_evolve PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kinevo_evolve PUBLIC kinevo_core Threads::Threads)
