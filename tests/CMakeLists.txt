# One test executable per *_test.cc; every one links the whole stack so that
# a test can drive the pipeline from C++ as a user would.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB GMAW_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(test_source ${GMAW_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} PRIVATE gmaw::codegen CLI11::CLI11 GTest::gtest_main GTest::gmock)
  # The tools' option parsers (apps/*_cli.h) are tested without a process.
  target_include_directories(${test_name} PRIVATE ${PROJECT_SOURCE_DIR}/apps)
  target_compile_definitions(${test_name} PRIVATE
    GMAW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GMAW_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gmaw_warnings(${test_name})
  # The checks of the main job's outputs run after it (fixture below).
  set(filter "")
  if(test_name STREQUAL "pipeline_test")
    set(filter TEST_FILTER "-PipelineOnTheSampleLog.*")
  endif()
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 ${filter}
    PROPERTIES ENVIRONMENT "GMAW_BIN_DIR=${PROJECT_BINARY_DIR}/apps")
endforeach()

# The main job on the sample log, as a fixture for the checks of its
# outputs (pipeline_test) and of its report in a real browser. It needs the
# cross compiler, hence the label.
if(TARGET gmaw-pipeline AND TARGET gmaw_firmware AND TARGET pipeline_test)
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
  # `cmake --install` to a fresh prefix, then the installed main job.
  add_test(NAME install_and_run
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_and_run.sh ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/install-run)
  set_tests_properties(install_and_run PROPERTIES LABELS firmware TIMEOUT 600 RUN_SERIAL ON)
  set_property(TARGET pipeline_test APPEND PROPERTY COMPILE_DEFINITIONS
    GMAW_PIPELINE_SAMPLE_DIR="${GMAW_PIPELINE_SAMPLE_DIR}")
  gtest_discover_tests(pipeline_test DISCOVERY_TIMEOUT 60 TEST_SUFFIX .sample
    TEST_FILTER "PipelineOnTheSampleLog.*"
    PROPERTIES FIXTURES_REQUIRED pipeline_sample LABELS firmware)
endif()
