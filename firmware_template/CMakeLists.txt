# The current-control firmware for the STM32F407VET6 of the welding power
# source, and the test image that proves its control path on QEMU's
# emulated Cortex-M4F. Cross-compiled:
#
#   cmake -S firmware_template -B build/fw -G Ninja \
#         -DCMAKE_TOOLCHAIN_FILE=firmware_template/cmake/arm-none-eabi.cmake
#   cmake --build build/fw
#
# (the host build does this itself, cmake/GmawFirmware.cmake). Outputs:
# gmaw_fw.elf, .bin, .hex, .map and gmaw_fw.size.txt (flash and RAM use);
# gmaw_fw_qemu_test.elf and gmaw_fw_qemu_prbs.elf.
cmake_minimum_required(VERSION 3.25)
project(gmaw_firmware VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "firmware_template builds for the STM32F407 only: configure with "
                      "-DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/cmake/arm-none-eabi.cmake")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 rather than -O3: the control step is what counts, and -O3's
# unrolling buys nothing there; debug information costs no flash.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -g")

option(GMAW_WERROR "Treat warnings in the firmware as errors" OFF)

# The board (ADC scaling, trip) and the converter come from the machine
# file through gmaw-codegen, in generated/gain_table.hpp (src/board_config.hpp).

set(GMAW_FW_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/linker/stm32f407vet6.ld)

# What every image compiles with: the Cortex-M4F with its single-precision
# FPU and the hard-float ABI; the controller core as the host uses it, the
# generated gain table, the board.
#
# -ffp-contract=off, as in the host build of the controller core: the
# Cortex-M4F has a fused multiply-add (VFMA.F32) that rounds a*b+c once,
# where x86-64 code rounds the product and the sum separately. Without
# contraction both targets round every operation the same way, so the
# firmware computes bit for bit what the host verified.
set(GMAW_FW_CPU_FLAGS -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard)
add_library(gmaw_fw_common INTERFACE)
target_compile_options(gmaw_fw_common INTERFACE ${GMAW_FW_CPU_FLAGS} -ffp-contract=off
  -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics
  -fno-use-cxa-atexit)
# Reproducible images: the debug information names the source and build
# folders as "firmware" and "build", wherever the tree was built (the
# pipeline builds in a staging folder of a random name).
target_compile_options(gmaw_fw_common INTERFACE
  -ffile-prefix-map=${CMAKE_CURRENT_SOURCE_DIR}=firmware
  -ffile-prefix-map=${CMAKE_CURRENT_BINARY_DIR}=build)
# newlib-nano for the memcpy and memset the compiler may call; the startup
# code replaces crt0.
target_link_options(gmaw_fw_common INTERFACE ${GMAW_FW_CPU_FLAGS} -nostartfiles
  --specs=nano.specs -Wl,--gc-sections)
target_include_directories(gmaw_fw_common INTERFACE
  ${CMAKE_CURRENT_SOURCE_DIR}/src
  ${CMAKE_CURRENT_SOURCE_DIR}/controller/include
  ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(gmaw_fw_common INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${GMAW_WERROR}>:-Werror>)
target_link_options(gmaw_fw_common INTERFACE -T${GMAW_FW_LINKER_SCRIPT})

# An image: the ELF with its map file, and for the firmware the .bin, .hex
# and size report.
function(gmaw_fw_image target)
  set_target_properties(${target} PROPERTIES SUFFIX .elf LINK_DEPENDS ${GMAW_FW_LINKER_SCRIPT})
  target_link_libraries(${target} PRIVATE gmaw_fw_common)
  target_link_options(${target} PRIVATE -Wl,-Map=$<TARGET_FILE_DIR:${target}>/${target}.map)
endfunction()

add_executable(gmaw_fw
  src/startup.cc src/clock.cc src/current_sensing.cc src/power_stage.cc
  src/safe_state.cc src/set_point_sensing.cc src/watchdog.cc src/main.cc)
gmaw_fw_image(gmaw_fw)
add_custom_command(TARGET gmaw_fw POST_BUILD
  COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:gmaw_fw> $<TARGET_FILE_DIR:gmaw_fw>/gmaw_fw.bin
  COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:gmaw_fw> $<TARGET_FILE_DIR:gmaw_fw>/gmaw_fw.hex
  COMMAND ${CMAKE_COMMAND} -DSIZE=${CMAKE_SIZE} -DELF=$<TARGET_FILE:gmaw_fw>
          -DREPORT=$<TARGET_FILE_DIR:gmaw_fw>/gmaw_fw.size.txt
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/SizeReport.cmake
  BYPRODUCTS gmaw_fw.bin gmaw_fw.hex gmaw_fw.map gmaw_fw.size.txt
  VERBATIM)

add_executable(gmaw_fw_qemu_test src/startup.cc test/qemu_main.cc test/control_step.cc)
# The excitation build's proof image (test/prbs_case.hpp).
add_executable(gmaw_fw_qemu_prbs src/startup.cc test/qemu_prbs_main.cc)
gmaw_fw_image(gmaw_fw_qemu_prbs)
target_include_directories(gmaw_fw_qemu_prbs PRIVATE test)
gmaw_fw_image(gmaw_fw_qemu_test)
target_include_directories(gmaw_fw_qemu_test PRIVATE test)
