// The translation unit CMake builds tests/CMakeLists.txt's precompiled header
// from (kinevo_test_pch); the header itself is CMake's, listed there.
