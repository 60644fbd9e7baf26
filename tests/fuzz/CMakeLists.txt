# The weld-log reader's libFuzzer target (clang only; the test command runs
# it through run_fuzzer.sh for a bounded time). The reader's parts (log, model, core) get
# the fuzzer's coverage instrumentation and the sanitizers in this build,
# so that what is fuzzed is the reader's own code, checked byte by byte.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GMAW_BUILD_FUZZERS needs clang: configure with CC=clang CXX=clang++")
endif()

set(GMAW_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
foreach(part core model log)
  target_compile_options(gmaw_${part} PRIVATE -fsanitize=fuzzer-no-link ${GMAW_FUZZ_FLAGS})
endforeach()

add_executable(fuzz_weld_log fuzz_weld_log.cc)
target_compile_options(fuzz_weld_log PRIVATE -fsanitize=fuzzer ${GMAW_FUZZ_FLAGS})
target_link_options(fuzz_weld_log PRIVATE -fsanitize=fuzzer ${GMAW_FUZZ_FLAGS})
target_link_libraries(fuzz_weld_log PRIVATE gmaw::log)
gmaw_warnings(fuzz_weld_log)
