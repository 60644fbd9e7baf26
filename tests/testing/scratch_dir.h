#pragma once
// What the tests that write files or run the built tools share: a folder
// of the running test's own, and the built tools.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace gmaw::testing {

// A fixture whose every test gets a fresh folder,
// <tmp>/<prefix>-<pid>-<test name> (ctest runs the tests of one program as
// parallel processes), removed with all it holds after the test.
class ScratchDirTest : public ::testing::Test {
 protected:
  explicit ScratchDirTest(const std::string& prefix)
      : dir_(std::filesystem::temp_directory_path() /
             (prefix + "-" + std::to_string(::getpid()) + "-" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name())) {}

  void SetUp() override { std::filesystem::create_directories(dir_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  const std::filesystem::path& dir() const { return dir_; }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
};

// The folder of the built tools: $GMAW_BIN_DIR (set by ctest), else this
// build's apps/.
inline std::string BinDir() {
  const char* dir = std::getenv("GMAW_BIN_DIR");
  return dir != nullptr ? dir : std::string(GMAW_BINARY_DIR) + "/apps";
}

// Runs `command` with /bin/sh; its exit status, or -1 if it did not exit.
inline int RunShell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace gmaw::testing
