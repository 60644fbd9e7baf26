cmake_minimum_required(VERSION 3.25)
# The sanitizer build's own type: -O2 with NDEBUG as the release, so that
# the instrumented closed-loop and Monte Carlo tests run in minutes, not
# hours, and line tables only: all a sanitizer's stack trace needs. Set
# before project(): enabling a language creates a custom type's flags in
# the cache, empty, and a set(CACHE) after it would leave them so (-O0).
set(CMAKE_C_FLAGS_SANITIZE "-O2 -g1 -DNDEBUG" CACHE STRING "C flags of the Sanitize build type")
set(CMAKE_CXX_FLAGS_SANITIZE "-O2 -g1 -DNDEBUG" CACHE STRING "C++ flags of the Sanitize build type")
project(gmaw VERSION 0.1.0 LANGUAGES C CXX)

# gmaw: identification, control design and firmware generation for the
# current control of GMAW (MIG/MAG) welding power sources.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GMAW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GMAW_BUILD_TESTS "Build the tests" ON)
option(GMAW_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(GMAW_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(GMAW_BUILD_FIRMWARE "Cross-compile the firmware (needs gcc-arm-none-eabi)" ON)
# The tools, the pipeline part and their suites (processes and command
# lines). Off in the sanitizer stage, which covers the parts through their
# own suites; the release stage runs the tools' suites.
option(GMAW_BUILD_TOOLS "Build the command-line tools, the pipeline and their tests" ON)

include(GNUInstallDirs)
include(cmake/GmawWarnings.cmake)
include(cmake/GmawPart.cmake)

if(GMAW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(Threads REQUIRED)
# Debian ships NLopt configs for the C and the C++ library under one name;
# the C++ one (nlopt.hpp) is wanted.
find_package(NLopt REQUIRED HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(FastFloat REQUIRED)

# Where the tools find the shipped data and the firmware template when run
# from the build tree; an installed tool uses the installed copies.
set(GMAW_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(firmware_template/controller)
add_subdirectory(libident)
add_subdirectory(libdesign)
add_subdirectory(libcodegen)
if(GMAW_BUILD_TOOLS)
  add_subdirectory(apps)
endif()

install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gmaw/data)
install(DIRECTORY firmware_template/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gmaw/firmware_template
  PATTERN "build*" EXCLUDE)

if(GMAW_BUILD_TESTS)
  enable_testing()
endif()
# Before tests/: the main job's tests need the firmware's targets.
if(GMAW_BUILD_FIRMWARE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/GmawFirmware.cmake)
  include(cmake/GmawFirmware.cmake)
endif()
if(GMAW_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(GMAW_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(GMAW_BUILD_FUZZERS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/CMakeLists.txt)
  add_subdirectory(tests/fuzz)
endif()
