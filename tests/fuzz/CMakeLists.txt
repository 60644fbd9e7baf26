# The readers' libFuzzer targets (clang only; the test command runs each
# through run_fuzzer.sh for a bounded time): the weld-log reader, and each
# JSON reader (model.json, spec.json, gains.json, design.json). The parts
# they read with get the sanitizers in this build, and the readers' own
# sources the fuzzer's coverage instrumentation, so that what is fuzzed is
# the readers' code, checked byte by byte. Only those sources: the test
# command builds the fuzzers in its sanitizer build, whose suites run the
# same parts, and the instrumentation of every comparison (trace-cmp) made
# the design's numerics there 40 % slower.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GMAW_BUILD_FUZZERS needs clang: configure with CC=clang CXX=clang++")
endif()

set(GMAW_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
foreach(part core model log design)
  target_compile_options(gmaw_${part} PRIVATE ${GMAW_FUZZ_FLAGS})
endforeach()
# The readers' sources, named with the folder whose CMakeLists.txt made
# their part (a source property is that folder's).
function(gmaw_fuzz_instrument folder)
  list(TRANSFORM ARGN PREPEND ${PROJECT_SOURCE_DIR}/${folder}/src/)
  set_property(SOURCE ${ARGN} DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}
               APPEND PROPERTY COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endfunction()
gmaw_fuzz_instrument(libident/core file_io.cc input_file.cc json_file.cc json_keys.cc
                     json_range.cc number_text.cc)
gmaw_fuzz_instrument(libident/log weld_log_reader.cc sample_column.cc)
gmaw_fuzz_instrument(libident/model circuit_model.cc machine.cc)
gmaw_fuzz_instrument(libdesign control_spec.cc controller_config.cc design_file.cc pid_gains.cc)

function(gmaw_fuzz_target name source)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${GMAW_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${GMAW_FUZZ_FLAGS})
  gmaw_warnings(${name})
endfunction()

gmaw_fuzz_target(fuzz_weld_log fuzz_weld_log.cc)
target_link_libraries(fuzz_weld_log PRIVATE gmaw::log)

foreach(reader model spec gains design)
  gmaw_fuzz_target(fuzz_${reader} fuzz_json_reader.cc)
  target_compile_definitions(fuzz_${reader} PRIVATE GMAW_FUZZ_JSON_READER="${reader}")
  target_link_libraries(fuzz_${reader} PRIVATE gmaw::design)
endforeach()
