# kinevo_session: what a user's session does across modules, shared by
# kinevo-cli and the editor (DESIGN §2, docs/SESSION.md): evolution sessions
# with the classifier term, the classifier's training and recognition setup,
# import as an undoable command. The only library that includes both evolve/
# and learn/; never includes ui/ or app/ (tests/tools/include_rules.sh).
file(GLOB_RECURSE KINEVO_SESSION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(kinevo_session STATIC ${KINEVO_SESSION_SOURCES})
target_include_directories(kinevo_session PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kinevo_session PUBLIC kinevo_core kinevo_assets kinevo_evolve kinevo_learn
                      nlohmann_json::nlohmann_json)
