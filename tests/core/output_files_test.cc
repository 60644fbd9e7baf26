#include "gmaw/core/output_files.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_manifest.h"
#include "testing/scratch_dir.h"

namespace gmaw {
namespace {

namespace fs = std::filesystem;

class OutputFilesTest : public testing::ScratchDirTest {
 protected:
  OutputFilesTest() : ScratchDirTest("gmaw-output-files") {}

  void Write(const std::string& name, const std::string& contents) {
    WriteFileAtomically(Path(name), contents);
  }
  // The folder's entries that are not `expected` names: temporaries left.
  std::size_t EntryCount() const {
    std::size_t count = 0;
    for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir())) ++count;
    return count;
  }
};

TEST_F(OutputFilesTest, RefusesAnOutputThatIsAnInputUnderAnyName) {
  Write("log.csv", "t_s,i_w_A\n");
  fs::create_hard_link(Path("log.csv"), Path("hard-link.csv"));
  fs::create_symlink(Path("log.csv"), Path("soft-link.csv"));
  const std::string dotted = (dir() / "." / "log.csv").string();
  for (const std::string& output :
       {Path("log.csv"), dotted, Path("hard-link.csv"), Path("soft-link.csv")}) {
    OutputFiles outputs({Path("log.csv")});
    EXPECT_THROW(outputs.Declare(output), InputError) << output;
  }
  EXPECT_EQ(ReadFile(Path("log.csv")), "t_s,i_w_A\n");
}

TEST_F(OutputFilesTest, RefusesTwoOutputsThatAreOneFile) {
  Write("a.json", "{}");
  fs::create_symlink(Path("a.json"), Path("b.json"));
  OutputFiles outputs;
  outputs.Declare(Path("a.json"));
  EXPECT_THROW(outputs.Declare(Path("b.json")), InputError);
  EXPECT_THROW(outputs.Declare(Path("a.json")), InputError);
}

TEST_F(OutputFilesTest, NothingChangesUntilCommitAndAnUncommittedRunLeavesNoTemporary) {
  Write("model.json", "old model");
  {
    OutputFiles outputs;
    outputs.Stage(Path("model.json"), "new model");
    outputs.Stage(Path("report.html"), "new report");
    EXPECT_EQ(ReadFile(Path("model.json")), "old model");
    EXPECT_FALSE(fs::exists(Path("report.html")));
  }  // destroyed without Commit: the run failed
  EXPECT_EQ(ReadFile(Path("model.json")), "old model");
  EXPECT_EQ(EntryCount(), 1u) << "a temporary was left behind";
}

TEST_F(OutputFilesTest, CommitPutsEveryStagedFileInPlace) {
  OutputFiles outputs;
  outputs.Stage(Path("model.json"), "model");
  outputs.Stage(Path("report.html"), "report");
  outputs.Commit();
  EXPECT_EQ(ReadFile(Path("model.json")), "model");
  EXPECT_EQ(ReadFile(Path("report.html")), "report");
  EXPECT_EQ(EntryCount(), 2u);
}

TEST_F(OutputFilesTest, AReplacedFileKeepsItsModeAndANewOneGetsTheUmasksMode) {
  Write("private.json", "old");
  ASSERT_EQ(::chmod(Path("private.json").c_str(), 0600), 0);
  WriteFileAtomically(Path("private.json"), "new");
  struct stat status {};
  ASSERT_EQ(::stat(Path("private.json").c_str(), &status), 0);
  EXPECT_EQ(status.st_mode & 07777, 0600u);

  const mode_t mask = ::umask(0);
  ::umask(mask);
  WriteFileAtomically(Path("fresh.json"), "new");
  ASSERT_EQ(::stat(Path("fresh.json").c_str(), &status), 0);
  EXPECT_EQ(status.st_mode & 07777, 0666u & ~mask);
}

TEST_F(OutputFilesTest, ASymbolicLinkIsFollowedAndStaysALink) {
  Write("real.json", "old");
  fs::create_symlink(Path("real.json"), Path("link.json"));
  WriteFileAtomically(Path("link.json"), "new");
  EXPECT_TRUE(fs::is_symlink(Path("link.json")));
  EXPECT_EQ(ReadFile(Path("real.json")), "new");
}

TEST_F(OutputFilesTest, ADanglingLinkAFolderAndAMissingFolderAreRefused) {
  fs::create_symlink(Path("nowhere.json"), Path("dangling.json"));
  fs::create_directory(Path("folder"));
  OutputFiles outputs;
  EXPECT_THROW(outputs.Declare(Path("dangling.json")), InputError);
  EXPECT_THROW(outputs.Declare(Path("folder")), InputError);
  EXPECT_THROW(outputs.Declare(Path("missing-dir/r.html")), InputError);
  EXPECT_THROW(outputs.Declare(""), InputError);
}

TEST_F(OutputFilesTest, ACharacterDeviceIsWrittenThroughNotReplaced) {
  WriteFileAtomically("/dev/null", "discarded");
  struct stat status {};
  ASSERT_EQ(::stat("/dev/null", &status), 0);
  EXPECT_TRUE(S_ISCHR(status.st_mode)) << "/dev/null was replaced by a regular file";
  EXPECT_THROW(WriteFileAtomically("/dev/full", "no room"), InputError);
  ASSERT_EQ(::stat("/dev/full", &status), 0);
  EXPECT_TRUE(S_ISCHR(status.st_mode));
}

TEST_F(OutputFilesTest, AFifoWithoutAReaderIsRefusedAndOneWithAReaderGetsTheContents) {
  ASSERT_EQ(::mkfifo(Path("pipe").c_str(), 0600), 0);
  EXPECT_THROW(WriteFileAtomically(Path("pipe"), "nobody reads"), InputError);
  std::string received;
  std::thread reader([&] {
    const int fd = ::open(Path("pipe").c_str(), O_RDONLY);
    char buffer[256];
    for (ssize_t n; fd >= 0 && (n = ::read(fd, buffer, sizeof buffer)) > 0;) {
      received.append(buffer, static_cast<std::size_t>(n));
    }
    if (fd >= 0) ::close(fd);
  });
  // The reader opens the FIFO in its own time: retry until it has.
  bool written = false;
  for (int attempt = 0; attempt < 500 && !written; ++attempt) {
    try {
      WriteFileAtomically(Path("pipe"), "through the pipe");
      written = true;
    } catch (const InputError&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  reader.join();
  EXPECT_TRUE(written);
  EXPECT_EQ(received, "through the pipe");
  struct stat status {};
  ASSERT_EQ(::stat(Path("pipe").c_str(), &status), 0);
  EXPECT_TRUE(S_ISFIFO(status.st_mode));
}

TEST_F(OutputFilesTest, AFullDiskWhileStagingLeavesEveryPreviousOutputAsItWas) {
  Write("model.json", "old model");
  Write("report.html", "old report");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The file-size limit stands in for a full disk: writes past it fail.
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{1000, 1000};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    int code = 1;
    {
      OutputFiles outputs;
      outputs.Stage(Path("model.json"), "new model");
      try {
        outputs.Stage(Path("report.html"), std::string(5000, 'x'));
      } catch (const InputError&) {
        code = 0;  // refused, as it should be; the run fails here
      }
    }
    ::_exit(code);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the write past the limit was not refused";
  EXPECT_EQ(ReadFile(Path("model.json")), "old model");
  EXPECT_EQ(ReadFile(Path("report.html")), "old report");
  EXPECT_EQ(EntryCount(), 2u) << "a temporary was left behind";
}

TEST_F(OutputFilesTest, SigtermRemovesTheTemporariesAndStillEndsTheProcessBySigterm) {
  fs::create_directories(Path("staging/firmware/build"));
  Write("staging/firmware/build/main.o", "object");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    OutputFiles outputs;
    outputs.Stage(Path("big.csv"), "half of a long log");
    RemoveOnSignal(Path("staging"));
    ::raise(SIGTERM);
    ::_exit(7);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_FALSE(fs::exists(Path("staging")));
  EXPECT_FALSE(fs::exists(Path("big.csv")));
  EXPECT_EQ(EntryCount(), 0u) << "a temporary survived SIGTERM";
}

TEST_F(OutputFilesTest, AManifestTellsAWholeRunFromAMixedSet) {
  Write("design.json", "design");
  Write("model.json", "model");
  EXPECT_NO_THROW(CheckAgainstOutputManifest(Path("design.json"))) << "no manifest: unchecked";

  WriteOutputManifest(dir().string(),
                      {{"design.json", Sha256Hex("design")}, {"model.json", Sha256Hex("model")}},
                      /*complete=*/true);
  EXPECT_NO_THROW(CheckAgainstOutputManifest(Path("design.json")));
  Write("design.json", "a design from another run");
  EXPECT_THROW(CheckAgainstOutputManifest(Path("design.json")), UnusableResult);
  Write("unlisted.json", "x");
  EXPECT_THROW(CheckAgainstOutputManifest(Path("unlisted.json")), UnusableResult);

  WriteOutputManifest(dir().string(), {{"model.json", Sha256Hex("model")}}, /*complete=*/false);
  EXPECT_THROW(CheckAgainstOutputManifest(Path("model.json")), UnusableResult)
      << "a commit that did not finish";
}

}  // namespace
}  // namespace gmaw
