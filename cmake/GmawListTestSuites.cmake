cmake_minimum_required(VERSION 3.25)
# cmake -P script run after a test executable is linked (see
# GmawTestSuites.cmake): lists its GoogleTest suites into a file that sets
# gmaw_test_suites, which ctest reads.
#   EXECUTABLE  the test executable
#   OUTPUT      the file to write
execute_process(COMMAND "${EXECUTABLE}" --gtest_list_tests
                OUTPUT_VARIABLE listing ERROR_VARIABLE errors RESULT_VARIABLE status
                TIMEOUT 60)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${EXECUTABLE} --gtest_list_tests failed (${status}): ${errors}")
endif()
# A suite's line starts in the first column and ends its name with a dot
# ("Suite." or "Prefix/Suite." for TEST_P), its tests' lines are indented.
string(REGEX MATCHALL "\n[A-Za-z_][A-Za-z0-9_/]*\\." lines "\n${listing}")
set(content "# Written by cmake/GmawListTestSuites.cmake from ${EXECUTABLE} --gtest_list_tests\n")
string(APPEND content "set(gmaw_test_suites\n")
foreach(line IN LISTS lines)
  string(REGEX REPLACE "^\n(.*)\\.$" "\\1" suite "${line}")
  string(APPEND content "  [==[${suite}]==]\n")
endforeach()
string(APPEND content ")\n")
if(NOT lines)
  message(FATAL_ERROR "${EXECUTABLE} lists no test suite")
endif()
file(WRITE "${OUTPUT}" "${content}")
