#pragma once
// The pieces of RunPipeline (pipeline.h) that are not a library call of
// their own: running a program, the staging folder, the firmware build.

#include <map>
#include <string>
#include <vector>

namespace gmaw::pipeline {

// Runs `argv` (argv[0] looked up on PATH) with stdout and stderr appended
// to `log_path`; returns the exit status (127 if it could not start).
int RunProgram(const std::vector<std::string>& argv, const std::string& log_path);

// The last `lines` lines of a text file ("" if unreadable).
std::string Tail(const std::string& path, int lines);

// Copies a firmware tree, leaving out build folders.
void CopyFirmwareTree(const std::string& from, const std::string& to);

// What the firmware build produced.
struct FirmwareBuild {
  std::string binary_dir;
  std::map<std::string, long> sizes;  // "flash_bytes", "ram_bytes", ... from gmaw_fw.size.txt
  // From the QEMU test image, when it ran: instructions per control step
  // (under -icount shift=0: instructions, not cycles).
  double instructions_per_step_mean = -1;
  double instructions_per_step_worst = -1;
  std::string qemu_message;
};

// Parses gmaw_fw.size.txt: its "key value" lines, by key.
std::map<std::string, long> ReadSizeReport(const std::string& path);

// Runs the QEMU test image and fills the instruction figures; leaves them
// at -1 with the reason in qemu_message when QEMU is missing or fails.
void MeasureInstructionsPerStep(const std::string& image, const std::string& log_path,
                                FirmwareBuild* build);

}  // namespace gmaw::pipeline
