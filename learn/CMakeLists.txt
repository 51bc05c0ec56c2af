# kinevo_learn: Fourier features, the MLP and the motion classifier (DESIGN §4).
# Depends on kinevo_core only; never on evolve/ or ui/ (tests/tools/include_rules.sh).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
# Debian's libkissfft-dev: headers in /usr/include/kissfft, libkissfft-float.so;
# the .pc file also defines kiss_fft_scalar=float for every user.
pkg_check_modules(KISSFFT REQUIRED IMPORTED_TARGET kissfft-float)

file(GLOB_RECURSE KINEVO_LEARN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(kinevo_learn STATIC ${KINEVO_LEARN_SOURCES})
target_include_directories(kinevo_learn PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kinevo_learn PUBLIC kinevo_core Eigen3::Eigen PkgConfig::KISSFFT)
