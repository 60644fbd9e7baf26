// The translation unit that builds the test suites' precompiled header
// (tests/CMakeLists.txt: gmaw_test_pch); every suite reuses it.
