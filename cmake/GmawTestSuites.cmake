# gmaw_add_test_suites(TARGET [SUFFIX s] [EXCLUDE suite...] [ONLY suite...]
#                      [LABELS label...] [TIMEOUT s] [ENVIRONMENT var=value]
#                      [FIXTURES_REQUIRED fixture])
#
# Registers one ctest test per GoogleTest suite of the executable TARGET
# (TEST(Suite, ...), TEST_F and the instantiations of TEST_P), run as
# `TARGET --gtest_filter=Suite.*`, with the given test properties. One per
# suite rather than one per test: a suite's shared fixture (a design, an
# identification) is then computed once for all its tests instead of once
# in every test's process, which was most of the test command's time under
# the sanitizers. The suites are listed from the built executable itself
# (--gtest_list_tests, after each link, as gtest_discover_tests does), so
# that none can be missed; a failing test is named in the suite's output.
# SUFFIX is appended to every ctest name; EXCLUDE and ONLY select suites.
function(gmaw_add_test_suites target)
  cmake_parse_arguments(SUITES "" "SUFFIX;TIMEOUT;ENVIRONMENT;FIXTURES_REQUIRED"
                        "EXCLUDE;ONLY;LABELS" ${ARGN})
  set(stem "${CMAKE_CURRENT_BINARY_DIR}/${target}${SUITES_SUFFIX}")
  # One listing per executable, however many registrations read it.
  set(listing "${CMAKE_CURRENT_BINARY_DIR}/${target}_suites.cmake")
  # The properties, as ctest will read them (each value bracket-quoted).
  set(properties "WORKING_DIRECTORY [==[${CMAKE_CURRENT_BINARY_DIR}]==]")
  foreach(property LABELS TIMEOUT ENVIRONMENT FIXTURES_REQUIRED)
    if(DEFINED SUITES_${property})
      string(APPEND properties " ${property} [==[${SUITES_${property}}]==]")
    endif()
  endforeach()
  get_target_property(listed ${target} GMAW_TEST_SUITES_LISTED)
  if(NOT listed)
    add_custom_command(TARGET ${target} POST_BUILD
      COMMAND ${CMAKE_COMMAND}
              -D "EXECUTABLE=$<TARGET_FILE:${target}>"
              -D "OUTPUT=${listing}"
              -P "${PROJECT_SOURCE_DIR}/cmake/GmawListTestSuites.cmake"
      BYPRODUCTS "${listing}"
      VERBATIM)
    set_target_properties(${target} PROPERTIES GMAW_TEST_SUITES_LISTED TRUE)
  endif()
  # What ctest reads: the suites listed at the last link, each selected by
  # EXCLUDE and ONLY and registered with its properties; before the first
  # build, a test that says the executable is not built, not none.
  file(GENERATE OUTPUT "${stem}_include.cmake" CONTENT
"cmake_policy(PUSH)
cmake_policy(SET CMP0057 NEW)
if(EXISTS [==[${listing}]==])
  include([==[${listing}]==])
  set(gmaw_exclude [==[${SUITES_EXCLUDE}]==])
  set(gmaw_only [==[${SUITES_ONLY}]==])
  foreach(gmaw_suite IN LISTS gmaw_test_suites)
    if(gmaw_suite IN_LIST gmaw_exclude OR (gmaw_only AND NOT gmaw_suite IN_LIST gmaw_only))
      continue()
    endif()
    add_test(\"\${gmaw_suite}${SUITES_SUFFIX}\" [==[$<TARGET_FILE:${target}>]==]
             \"--gtest_filter=\${gmaw_suite}.*\")
    set_tests_properties(\"\${gmaw_suite}${SUITES_SUFFIX}\" PROPERTIES ${properties})
  endforeach()
else()
  add_test([==[${target}${SUITES_SUFFIX}_NOT_BUILT]==] [==[${target}${SUITES_SUFFIX}_NOT_BUILT]==])
endif()
cmake_policy(POP)
")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${stem}_include.cmake")
endfunction()
