# Executables. kinevo-cli: the headless command line (info, export, evolve,
# train, render, ...). kinevo: the editor, once ui/ exists.
add_executable(kinevo-cli cli/main.cpp)
target_link_libraries(kinevo-cli PRIVATE kinevo_core kinevo_assets)
