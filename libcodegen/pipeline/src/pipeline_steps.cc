#include "pipeline_steps.h"
#include "pipeline_report.h"

#include <spawn.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gmaw/core/output_files.h"
#include "gmaw/core/errors.h"

extern char** environ;

namespace gmaw::pipeline {
namespace fs = std::filesystem;

int RunProgram(const std::vector<std::string>& argv, const std::string& log_path) {
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  // A process group of its own, which a SIGINT or SIGTERM to the pipeline
  // stops as a whole before the staging folder it builds in is removed.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, &attributes, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (spawned != 0) return 127;
  StopOnSignal(pid);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      ForgetChildOnSignal(pid);
      return 127;
    }
  }
  ForgetChildOnSignal(pid);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string Tail(const std::string& path, int lines) {
  std::ifstream in(path);
  std::deque<std::string> last;
  std::string line;
  while (std::getline(in, line)) {
    last.push_back(line);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string text;
  for (const std::string& kept : last) text += kept + "\n";
  return text;
}

void CopyFirmwareTree(const std::string& from, const std::string& to) {
  if (!fs::is_directory(from)) {
    throw InputError(from + ": the firmware folder does not exist");
  }
  fs::create_directories(to);
  for (auto it = fs::recursive_directory_iterator(from); it != fs::recursive_directory_iterator();
       ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && (name.rfind("build", 0) == 0 || name == ".git")) {
      it.disable_recursion_pending();
      continue;
    }
    const fs::path target = fs::path(to) / fs::relative(it->path(), from);
    if (it->is_directory()) {
      fs::create_directories(target);
    } else if (it->is_regular_file()) {
      fs::copy_file(it->path(), target, fs::copy_options::overwrite_existing);
    }
  }
}

namespace {

// The lines "KEY NUMBER" of a text file (gmaw_fw.size.txt, the QEMU test
// image's output), by key; other lines are passed over.
template <typename Number>
std::map<std::string, Number> ReadKeyNumberLines(const std::string& path) {
  std::map<std::string, Number> values;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string key;
    Number value = 0;
    if (fields >> key >> value && fields.eof()) values[key] = value;
  }
  return values;
}

}  // namespace

std::map<std::string, long> ReadSizeReport(const std::string& path) {
  return ReadKeyNumberLines<long>(path);
}

void MeasureInstructionsPerStep(const std::string& image, const std::string& log_path,
                                FirmwareBuild* build) {
  if (!fs::exists(image)) {
    build->qemu_message = "no QEMU test image at " + image;
    return;
  }
  // timeout only stops a hung emulator; the image runs in about a second.
  const int status = RunProgram({"timeout", "120", "qemu-system-arm", "-M", "netduinoplus2",
                                 "-nographic", "-semihosting-config", "enable=on,target=native",
                                 "-icount", "shift=0", "-kernel", image},
                                log_path);
  if (status != 0) {
    build->qemu_message = "the QEMU test image exited with status " + std::to_string(status);
    return;
  }
  std::map<std::string, double> values = ReadKeyNumberLines<double>(log_path);
  const auto has = [&](const char* key) { return values.count(key) > 0; };
  if (!(has("calibration_ticks") && has("calibration_instructions") && has("steps") &&
        has("step_ticks_total") && has("step_ticks_max")) ||
      values["calibration_instructions"] <= 0 || values["steps"] <= 0) {
    build->qemu_message = "the QEMU test image printed no step counts";
    return;
  }
  const double ticks_per_instruction =
      values["calibration_ticks"] / values["calibration_instructions"];
  build->instructions_per_step_mean =
      values["step_ticks_total"] / values["steps"] / ticks_per_instruction;
  // A single SysTick read is uncertain by one tick.
  build->instructions_per_step_worst = (values["step_ticks_max"] + 1) / ticks_per_instruction;
  build->qemu_message = "measured on QEMU netduinoplus2 (Cortex-M4F), -icount shift=0";
}

FirmwareBuild BuildFirmware(const std::string& firmware_dir_given,
                            const std::string& binary_dir_given,
                            const std::string& artifacts_dir) {
  // Absolute, as CMake resolves a relative toolchain file against the
  // build folder, not the folder it was started in.
  const std::string firmware_dir = fs::absolute(firmware_dir_given).lexically_normal().string();
  const std::string binary_dir = fs::absolute(binary_dir_given).lexically_normal().string();
  FirmwareBuild build;
  build.binary_dir = binary_dir;
  const std::string toolchain = (fs::path(firmware_dir) / "cmake" / "arm-none-eabi.cmake").string();
  if (!fs::exists(toolchain)) {
    throw InputError(firmware_dir + ": not a gmaw firmware tree (no cmake/arm-none-eabi.cmake)");
  }
  const std::string log = (fs::path(artifacts_dir) / "firmware-build.log").string();
  const std::vector<std::vector<std::string>> commands = {
      {"cmake", "-S", firmware_dir, "-B", binary_dir, "-DCMAKE_TOOLCHAIN_FILE=" + toolchain,
       "-DCMAKE_BUILD_TYPE=Release"},
      {"cmake", "--build", binary_dir, "-j", std::to_string(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)))}};
  for (const auto& command : commands) {
    const int status = RunProgram(command, log);
    if (status != 0) {
      std::string line;
      for (const std::string& arg : command) line += (line.empty() ? "" : " ") + arg;
      throw std::runtime_error("`" + line + "` failed with status " + std::to_string(status) +
                               ":\n" + Tail(log, 25));
    }
  }
  for (const char* name : {"gmaw_fw.elf", "gmaw_fw.bin", "gmaw_fw.hex", "gmaw_fw.map",
                           "gmaw_fw.size.txt"}) {
    const fs::path built = fs::path(binary_dir) / name;
    if (!fs::exists(built)) {
      throw std::runtime_error("the firmware build made no " + built.string());
    }
    fs::copy_file(built, fs::path(artifacts_dir) / name, fs::copy_options::overwrite_existing);
  }
  build.sizes = ReadSizeReport((fs::path(binary_dir) / "gmaw_fw.size.txt").string());
  MeasureInstructionsPerStep((fs::path(binary_dir) / "gmaw_fw_qemu_test.elf").string(),
                             (fs::path(artifacts_dir) / "qemu.log").string(), &build);
  return build;
}

}  // namespace gmaw::pipeline
