# The readers' libFuzzer targets (clang only; the test command runs each
# through run_fuzzer.sh for a bounded time): the weld-log reader, and each
# JSON reader (model.json, spec.json, gains.json, design.json). The parts
# they read with get the fuzzer's coverage instrumentation and the
# sanitizers in this build, so that what is fuzzed is the readers' own
# code, checked byte by byte.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GMAW_BUILD_FUZZERS needs clang: configure with CC=clang CXX=clang++")
endif()

set(GMAW_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
foreach(part core model log design)
  target_compile_options(gmaw_${part} PRIVATE -fsanitize=fuzzer-no-link ${GMAW_FUZZ_FLAGS})
endforeach()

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
