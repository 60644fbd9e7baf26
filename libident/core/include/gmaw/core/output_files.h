#pragma once
// The files one run of a tool writes: checked before any work, staged while
// the run goes on, and committed together only when the whole run has
// succeeded. A run that fails at any point, for any reason (bad input, a
// result that must not be used, a full disk, SIGINT or SIGTERM), leaves
// every file it would have written as it was.
//
//   OutputFiles outputs(input_paths);        // the files the run reads
//   outputs.Declare(model_path);             // before any work: refused here
//   outputs.Declare(report_path);            //   rather than after a long fit
//   ... the work ...
//   outputs.Stage(model_path, model_text);   // a temporary beside the target
//   outputs.Stage(report_path, report_text);
//   outputs.Commit();                        // every staged file in place
//
// What an output may be (docs/INTERFACES.md, "Outputs"):
// - never one of the run's inputs, nor another output of the same run,
//   compared by device and inode after following symbolic links, so that
//   `-o LOG`, `-o ./LOG` and a hard link to LOG are all refused;
// - a regular file or a path that does not exist yet (its folder must):
//   written to a temporary in the same folder, flushed, then renamed over
//   the target; an existing file keeps its permission bits (and owner,
//   where the process may set it), a new one gets 0666 less the umask;
// - a symbolic link: followed; the file it points to is replaced and the
//   link stays a link (a dangling link is refused);
// - a character device or a FIFO (`-o /dev/null`): written through at
//   commit, never replaced by a regular file; a FIFO without a reader is
//   refused rather than waited for;
// - a folder, a block device or a socket: refused.
// Each refusal is an InputError naming the path (exit 2).
//
// Temporaries are removed when the run fails or the object is destroyed
// uncommitted, and on SIGINT, SIGTERM and SIGHUP (the signal is then
// re-raised, so the exit status still says which signal ended the run).

#include <functional>
#include <string>
#include <string_view>
#include <sys/types.h>
#include <vector>

namespace gmaw {

class OutputFiles {
 public:
  // `inputs`: every file the run reads. A path that does not exist is not
  // an input (the run's reader will say so).
  explicit OutputFiles(const std::vector<std::string>& inputs = {});
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  // Adds a file the run reads after construction (a file named inside an
  // input, say).
  void AddInput(const std::string& path);

  // Checks that `path` may be written by this run (the rules above);
  // throws InputError naming it otherwise. Declaring the same path twice
  // is refused: two outputs of one run cannot be one file.
  void Declare(const std::string& path);

  // Writes `contents` for the declared `path` to its temporary now (so a
  // full disk fails here, before anything is replaced); a path not yet
  // declared is declared first.
  void Stage(const std::string& path, std::string_view contents);

  // The same for contents too large to hold at once (a weld log of
  // gigabytes): `produce` writes them piece by piece to the sink it is
  // given. A devices' or FIFO's contents are still held until Commit.
  using ChunkSink = std::function<void(std::string_view)>;
  using ChunkProducer = std::function<void(const ChunkSink&)>;
  void Stage(const std::string& path, const ChunkProducer& produce);

  // Puts every staged file in place: renames (regular targets) first, then
  // writes through (devices, FIFOs). After Commit the object holds nothing.
  void Commit();

  // The paths staged so far, in the order they were staged.
  std::vector<std::string> StagedPaths() const;

 private:
  struct Target {
    std::string path;         // as given
    std::string destination;  // what is written: the link's target resolved
    bool write_through = false;
    bool exists = false;
    mode_t mode = 0;
    uid_t owner = 0;
    gid_t group = 0;
    std::string temporary;    // the staged file, empty until staged
    std::string contents;     // write-through targets keep theirs until commit
    bool staged = false;
  };
  Target& Find(const std::string& path);
  void Discard();

  struct Identity {
    dev_t device;
    ino_t inode;
    std::string path;
  };
  std::vector<Identity> inputs_;
  std::vector<Identity> outputs_;
  std::vector<Target> targets_;
};

// Writes one file as OutputFiles does (the rules above), for a run whose
// only output it is. Throws InputError naming the path on failure; the
// previous file, if any, is then untouched.
void WriteFileAtomically(const std::string& path, std::string_view contents);

// Removes `path` (a file, or a folder and everything in it) if the process
// is ended by SIGINT, SIGTERM or SIGHUP before Forget(path): for staging
// folders and temporaries outside OutputFiles. Paths are held in a fixed
// table (64 entries); Remember returns false when it is full.
bool RemoveOnSignal(const std::string& path);
void ForgetOnSignal(const std::string& path);

// Sends the signal on to a child's process group and waits for the child,
// before the paths are removed, so that no child (a firmware build) goes
// on writing into a staging folder being removed. For children started in
// a process group of their own (posix_spawn's POSIX_SPAWN_SETPGROUP, 0);
// `child` is the group's leader. A table of 16; false when full.
bool StopOnSignal(pid_t child);
void ForgetChildOnSignal(pid_t child);

}  // namespace gmaw
