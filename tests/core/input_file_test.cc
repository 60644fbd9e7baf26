// Inputs are opened without blocking and only regular files are read: a
// FIFO with no writer, a device or a directory is refused, naming it.

#include "gmaw/core/input_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "testing/input_error.h"

namespace gmaw {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

class InputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = std::filesystem::path(GMAW_BINARY_DIR) /
                 ("input_file_test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(directory_);
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }
  std::string PathOf(const std::string& name) const { return (directory_ / name).string(); }
  std::filesystem::path directory_;
};

TEST_F(InputFileTest, RefusesAFifoWithNoWriterInsteadOfWaitingForOne) {
  const std::string fifo = PathOf("spec.json");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(testing::InputErrorOf([&] { ReadFile(fifo); }),
              AllOf(StartsWith(fifo + ": "), HasSubstr("a FIFO"), HasSubstr("regular file")));
  EXPECT_THAT(testing::InputErrorOf([&] { JsonDocument::Load(fifo); }), StartsWith(fifo + ": "));
}

TEST_F(InputFileTest, RefusesADeviceAndADirectory) {
  EXPECT_THAT(testing::InputErrorOf([] { ReadFile("/dev/zero"); }),
              AllOf(StartsWith("/dev/zero: "), HasSubstr("character device")));
  EXPECT_THAT(testing::InputErrorOf([&] { ReadFile(directory_.string()); }), HasSubstr("a directory"));
  EXPECT_THAT(testing::InputErrorOf([&] { ReadFile(PathOf("absent.json")); }), HasSubstr("cannot open"));
}

TEST_F(InputFileTest, ReadsARegularFileWhole) {
  const std::string path = PathOf("model.json");
  const std::string contents(100000, 'x');
  WriteFileAtomically(path, contents);
  EXPECT_EQ(ReadFile(path), contents);
  WriteFileAtomically(path, "");
  EXPECT_EQ(ReadFile(path), "");
}

}  // namespace
}  // namespace gmaw
