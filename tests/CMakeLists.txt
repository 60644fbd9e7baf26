# One test executable per part: tests/PART/*_test.cc make gmaw_PART_tests,
# linked against that part and what its tests drive. Helpers shared by the
# suites are in tests/testing/. Every GoogleTest suite is one ctest test,
# labelled with its part; the parts whose suites run in seconds also carry
# the label "quick" (ctest -L quick: the developer's inner loop).
find_package(GTest REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/GmawTestSuites.cmake)

# Through the precompiled header, GCC 12 also reports -Wstringop-overflow
# and -Warray-bounds inside libstdc++ for `"literal" + std::string` (the
# same false positive as GCC bug 105329, see cmake/GmawWarnings.cmake).
function(gmaw_test_warnings target)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-stringop-overflow -Wno-array-bounds)
  endif()
endfunction()

# gmaw_test_suite(PART [QUICK] LINK target... [EXCLUDE suite...])
function(gmaw_test_suite part)
  cmake_parse_arguments(SUITE "QUICK" "" "LINK;EXCLUDE" ${ARGN})
  set(target gmaw_${part}_tests)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/*_test.cc)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${SUITE_LINK} GTest::gtest_main GTest::gmock)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    GMAW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GMAW_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(GMAW_SANITIZE)
    # For the few tests that take a subset of their cases under the sanitizers.
    target_compile_definitions(${target} PRIVATE GMAW_SANITIZER_BUILD=1)
  endif()
  # The tests' own code needs no more than -O1 (the parts under test keep
  # their build type's optimisation): at -O3 the assertions' and CLI11's
  # inline code took a third more of the suites' compile time.
  target_compile_options(${target} PRIVATE -O1)
  # The heavy headers the tests include, compiled once for every suite.
  if(NOT TARGET gmaw_test_pch)
    add_library(gmaw_test_pch STATIC ${CMAKE_CURRENT_SOURCE_DIR}/testing/precompiled.cc)
    target_link_libraries(gmaw_test_pch PRIVATE GTest::gtest GTest::gmock CLI11::CLI11
                                                nlohmann_json::nlohmann_json Eigen3::Eigen)
    target_compile_options(gmaw_test_pch PRIVATE -O1)
    target_precompile_headers(gmaw_test_pch PRIVATE
      <gtest/gtest.h> <gmock/gmock.h> <nlohmann/json.hpp> <CLI/CLI.hpp> <Eigen/Core>
      <filesystem> <string> <vector>)
    gmaw_warnings(gmaw_test_pch)
    gmaw_test_warnings(gmaw_test_pch)
  endif()
  target_precompile_headers(${target} REUSE_FROM gmaw_test_pch)
  # A part's test files are compiled a few at a time as one unit: the
  # templates they share (GoogleTest's, the JSON library's, Eigen's) are
  # then instantiated and optimised once per batch instead of once per
  # file, most of the suites' compile time. Each file's helpers have
  # names of their own for it; the shared ones are in tests/testing/.
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
  gmaw_warnings(${target})
  gmaw_test_warnings(${target})
  set(labels ${part})
  if(SUITE_QUICK)
    list(APPEND labels quick)
  endif()
  # A test that hangs (an unbounded search, a reader waiting for a writer)
  # fails at its TIMEOUT: the longest suite runs a minute in release and a
  # few minutes under the sanitizers.
  gmaw_add_test_suites(${target} EXCLUDE ${SUITE_EXCLUDE} LABELS ${labels} TIMEOUT 900
    ENVIRONMENT "GMAW_BIN_DIR=${PROJECT_BINARY_DIR}/apps")
endfunction()

gmaw_test_suite(core QUICK LINK gmaw::core)
gmaw_test_suite(log QUICK LINK gmaw::log gmaw::sim)
gmaw_test_suite(model QUICK LINK gmaw::model)
gmaw_test_suite(sim QUICK LINK gmaw::sim)
gmaw_test_suite(report QUICK LINK gmaw::report)
gmaw_test_suite(controller QUICK LINK gmaw::controller)
target_include_directories(gmaw_controller_tests PRIVATE ${PROJECT_SOURCE_DIR}/firmware_template/src)
gmaw_test_suite(ident LINK gmaw::ident gmaw::sim)
gmaw_test_suite(design LINK gmaw::design)
gmaw_test_suite(codegen QUICK LINK gmaw::codegen)
if(GMAW_BUILD_TOOLS)
  # The tools' option parsers (apps/*_cli.h) are tested without a process,
  # and the tools themselves as processes.
  gmaw_test_suite(tools LINK gmaw::pipeline CLI11::CLI11)
  target_include_directories(gmaw_tools_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps)
  # The checks of the main job's outputs run after it (fixture below).
  gmaw_test_suite(pipeline LINK gmaw::pipeline CLI11::CLI11
    EXCLUDE PipelineOnTheSampleLog PipelineOnTheSampleProcedure)
  target_include_directories(gmaw_pipeline_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps)
endif()

# The main job on the sample log, as a fixture for the checks of its
# outputs (pipeline tests) and of its report in a real browser. It needs the
# cross compiler, hence the label.
if(TARGET gmaw-pipeline AND TARGET gmaw_firmware)
  set(GMAW_PIPELINE_SAMPLE_DIR ${CMAKE_CURRENT_BINARY_DIR}/pipeline-sample)
  add_test(NAME pipeline_sample_run
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_pipeline_sample.sh
                   $<TARGET_FILE:gmaw-pipeline> ${PROJECT_SOURCE_DIR} ${GMAW_PIPELINE_SAMPLE_DIR})
  set_tests_properties(pipeline_sample_run PROPERTIES
    FIXTURES_SETUP pipeline_sample LABELS firmware TIMEOUT 600 RUN_SERIAL ON)
  find_program(GMAW_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  add_test(NAME report_in_browser
           COMMAND ${GMAW_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/report_in_browser.py
                   ${GMAW_PIPELINE_SAMPLE_DIR}/out/report.html
                   ${GMAW_PIPELINE_SAMPLE_DIR}/report-screenshot.png)
  set_tests_properties(report_in_browser PROPERTIES
    FIXTURES_REQUIRED pipeline_sample LABELS firmware TIMEOUT 300)
  add_test(NAME pipeline_reproducible
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pipeline_reproducible.sh
                   $<TARGET_FILE:gmaw-pipeline> ${GMAW_PIPELINE_SAMPLE_DIR})
  set_tests_properties(pipeline_reproducible PROPERTIES
    FIXTURES_REQUIRED pipeline_sample LABELS firmware TIMEOUT 600 RUN_SERIAL ON)
  # `cmake --install` to a fresh prefix, then the installed main job.
  add_test(NAME install_and_run
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_and_run.sh ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/install-run)
  set_tests_properties(install_and_run PROPERTIES LABELS firmware TIMEOUT 600 RUN_SERIAL ON)
  set_property(TARGET gmaw_pipeline_tests APPEND PROPERTY COMPILE_DEFINITIONS
    GMAW_PIPELINE_SAMPLE_DIR="${GMAW_PIPELINE_SAMPLE_DIR}")
  gmaw_add_test_suites(gmaw_pipeline_tests SUFFIX .sample ONLY PipelineOnTheSampleLog
    FIXTURES_REQUIRED pipeline_sample LABELS pipeline firmware TIMEOUT 900)
  # The same on the sample procedure (three logs at three set-points): the
  # model family, the gain schedule and the scheduled firmware.
  set(GMAW_PIPELINE_PROCEDURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/pipeline-procedure)
  add_test(NAME pipeline_procedure_run
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_pipeline_sample.sh
                   $<TARGET_FILE:gmaw-pipeline> ${PROJECT_SOURCE_DIR} ${GMAW_PIPELINE_PROCEDURE_DIR}
                   --machine ${PROJECT_SOURCE_DIR}/data/machine-paper.json
                   ${PROJECT_SOURCE_DIR}/data/procedure-4.csv
                   ${PROJECT_SOURCE_DIR}/data/procedure-7.csv
                   ${PROJECT_SOURCE_DIR}/data/procedure-10.csv)
  set_tests_properties(pipeline_procedure_run PROPERTIES
    FIXTURES_SETUP pipeline_procedure LABELS firmware TIMEOUT 600 RUN_SERIAL ON)
  set_property(TARGET gmaw_pipeline_tests APPEND PROPERTY COMPILE_DEFINITIONS
    GMAW_PIPELINE_PROCEDURE_DIR="${GMAW_PIPELINE_PROCEDURE_DIR}")
  gmaw_add_test_suites(gmaw_pipeline_tests SUFFIX .procedure ONLY PipelineOnTheSampleProcedure
    FIXTURES_REQUIRED pipeline_procedure LABELS pipeline firmware TIMEOUT 900)
endif()
