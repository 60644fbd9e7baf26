# The STM32F407 firmware, cross-compiled from the host build (included by
# the top-level CMakeLists.txt when GMAW_BUILD_FIRMWARE is on):
#
#   gmaw_firmware    configures and builds firmware_template/ with its
#                    arm-none-eabi toolchain file into <build>/firmware:
#                    gmaw_fw.elf/.bin/.hex/.map, gmaw_fw.size.txt and the
#                    QEMU test image gmaw_fw_qemu_test.elf. Part of the
#                    default build, and rebuilt whenever the host build
#                    runs (a no-op when nothing changed, a recompile of
#                    what includes generated/gain_table.hpp after
#                    gmaw-codegen wrote it).
#   gmaw_fw_closed_loop_host
#                    the same closed loop on x86-64, for the bit-identity
#                    proof.
#   firmware_qemu_test
#                    that proof, the instruction count and the size
#                    limits (ctest label "firmware").
include(ExternalProject)

find_program(GMAW_ARM_GXX arm-none-eabi-g++)
find_program(GMAW_QEMU qemu-system-arm)
if(NOT GMAW_ARM_GXX)
  message(FATAL_ERROR "GMAW_BUILD_FIRMWARE needs arm-none-eabi-g++ (Debian: gcc-arm-none-eabi, "
                      "libnewlib-arm-none-eabi, libstdc++-arm-none-eabi-newlib); "
                      "or configure with -DGMAW_BUILD_FIRMWARE=OFF")
endif()

set(GMAW_FW_SOURCE_DIR ${PROJECT_SOURCE_DIR}/firmware_template)
set(GMAW_FW_BINARY_DIR ${PROJECT_BINARY_DIR}/firmware)

ExternalProject_Add(gmaw_firmware
  SOURCE_DIR ${GMAW_FW_SOURCE_DIR}
  BINARY_DIR ${GMAW_FW_BINARY_DIR}
  CMAKE_ARGS
    -DCMAKE_TOOLCHAIN_FILE=${GMAW_FW_SOURCE_DIR}/cmake/arm-none-eabi.cmake
    -DCMAKE_BUILD_TYPE=Release
    -DGMAW_WERROR=${GMAW_WERROR}
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  BUILD_BYPRODUCTS
    ${GMAW_FW_BINARY_DIR}/gmaw_fw.elf ${GMAW_FW_BINARY_DIR}/gmaw_fw.bin
    ${GMAW_FW_BINARY_DIR}/gmaw_fw.hex ${GMAW_FW_BINARY_DIR}/gmaw_fw.size.txt
    ${GMAW_FW_BINARY_DIR}/gmaw_fw_qemu_test.elf ${GMAW_FW_BINARY_DIR}/gmaw_fw_qemu_prbs.elf
  USES_TERMINAL_BUILD ON)

# The host build of the closed loop: the same sources, the same
# -ffp-contract=off (through gmaw::controller).
add_executable(gmaw_fw_closed_loop_host
  ${GMAW_FW_SOURCE_DIR}/test/host_main.cc ${GMAW_FW_SOURCE_DIR}/test/control_step.cc)
target_include_directories(gmaw_fw_closed_loop_host PRIVATE
  ${GMAW_FW_SOURCE_DIR}/src ${GMAW_FW_SOURCE_DIR}/test ${GMAW_FW_SOURCE_DIR})
target_link_libraries(gmaw_fw_closed_loop_host PRIVATE gmaw::controller)
target_compile_options(gmaw_fw_closed_loop_host PRIVATE -ffp-contract=off)
gmaw_warnings(gmaw_fw_closed_loop_host)

if(GMAW_BUILD_TESTS)
  if(NOT GMAW_QEMU)
    message(FATAL_ERROR "the firmware's tests need qemu-system-arm (Debian: qemu-system-arm)")
  endif()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(firmware_qemu_test ${GMAW_FW_SOURCE_DIR}/test/qemu_proof_test.cc)
  target_include_directories(firmware_qemu_test PRIVATE
    ${GMAW_FW_SOURCE_DIR}/src ${GMAW_FW_SOURCE_DIR}/test ${GMAW_FW_SOURCE_DIR})
  # gmaw::codegen and gmaw::sim: the excitation proof checks the case
  # against codegen's register and the simulator's sequence.
  target_link_libraries(firmware_qemu_test PRIVATE gmaw::controller gmaw::codegen gmaw::sim
    GTest::gtest_main)
  target_compile_definitions(firmware_qemu_test PRIVATE
    GMAW_QEMU="${GMAW_QEMU}"
    GMAW_FW_QEMU_IMAGE="${GMAW_FW_BINARY_DIR}/gmaw_fw_qemu_test.elf"
    GMAW_FW_QEMU_PRBS_IMAGE="${GMAW_FW_BINARY_DIR}/gmaw_fw_qemu_prbs.elf"
    GMAW_FW_HOST_PROGRAM="$<TARGET_FILE:gmaw_fw_closed_loop_host>"
    GMAW_FW_SIZE_REPORT="${GMAW_FW_BINARY_DIR}/gmaw_fw.size.txt")
  gmaw_warnings(firmware_qemu_test)
  add_dependencies(firmware_qemu_test gmaw_firmware gmaw_fw_closed_loop_host)
  gtest_discover_tests(firmware_qemu_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS firmware)
endif()
