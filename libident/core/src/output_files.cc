#include "gmaw/core/output_files.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include "gmaw/core/errors.h"

namespace gmaw {
namespace {

namespace fs = std::filesystem;

// --- Removal on signals -------------------------------------------------
// A fixed table, so that the handler touches no allocator: each slot holds
// an absolute path and a flag saying whether it is in use.

constexpr int kSignalSlots = 64;
constexpr std::size_t kSignalPathBytes = 4096;
struct SignalSlot {
  std::atomic<bool> used{false};
  char path[kSignalPathBytes] = {};
};
SignalSlot g_slots[kSignalSlots];
constexpr int kChildSlots = 16;
std::atomic<pid_t> g_children[kChildSlots];
std::atomic<bool> g_handlers_installed{false};

// One entry of getdents64's buffer (linux/dirent.h's linux_dirent64).
struct DirectoryEntry {
  ino64_t inode;
  off64_t offset;
  unsigned short length;
  unsigned char type;
  char name[1];
};

// Removes `name` under the folder `directory` (a file, or a folder and
// what it holds), with async-signal-safe system calls only.
void RemoveTree(int directory, const char* name, int depth) {
  if (::unlinkat(directory, name, 0) == 0 || errno == ENOENT) return;
  if (depth > 32) return;
  const int fd = ::openat(directory, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return;
  alignas(8) char buffer[4096];
  // Entries removed while the folder is read may shift the rest: read it
  // again from the start until a pass finds nothing left to remove.
  for (int pass = 0; pass < 16; ++pass) {
    bool removed_any = false;
    ::lseek(fd, 0, SEEK_SET);
    for (;;) {
      const long bytes = ::syscall(SYS_getdents64, fd, buffer, sizeof buffer);
      if (bytes <= 0) break;
      for (long at = 0; at < bytes;) {
        const auto* entry = reinterpret_cast<const DirectoryEntry*>(buffer + at);
        at += entry->length;
        const char* entry_name = entry->name;
        if (entry_name[0] == '.' &&
            (entry_name[1] == '\0' || (entry_name[1] == '.' && entry_name[2] == '\0'))) {
          continue;
        }
        RemoveTree(fd, entry_name, depth + 1);
        removed_any = true;
      }
    }
    if (!removed_any) break;
  }
  ::close(fd);
  ::unlinkat(directory, name, AT_REMOVEDIR);
}

extern "C" void RemoveRememberedPathsAndReraise(int signal_number) {
  const int saved_errno = errno;
  for (std::atomic<pid_t>& child : g_children) {
    const pid_t pid = child.load();
    if (pid <= 0) continue;
    ::kill(-pid, signal_number);
    ::waitpid(pid, nullptr, 0);
  }
  for (SignalSlot& slot : g_slots) {
    if (slot.used.load()) RemoveTree(AT_FDCWD, slot.path, 0);
  }
  errno = saved_errno;
  struct sigaction action {};
  action.sa_handler = SIG_DFL;
  ::sigemptyset(&action.sa_mask);
  ::sigaction(signal_number, &action, nullptr);
  ::raise(signal_number);
}

void InstallSignalHandlers() {
  if (g_handlers_installed.exchange(true)) return;
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction previous {};
    if (::sigaction(signal_number, nullptr, &previous) != 0) continue;
    // A signal the caller chose to ignore (nohup) stays ignored.
    if (previous.sa_handler == SIG_IGN) continue;
    struct sigaction action {};
    action.sa_handler = RemoveRememberedPathsAndReraise;
    ::sigemptyset(&action.sa_mask);
    ::sigaction(signal_number, &action, nullptr);
  }
}

std::string Absolute(const std::string& path) {
  std::error_code error;
  const fs::path absolute = fs::absolute(path, error);
  return error ? path : absolute.lexically_normal().string();
}

// --- Outputs -------------------------------------------------------------

std::string Reason() { return std::strerror(errno); }

mode_t NewFileMode() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}

void WriteAll(int fd, std::string_view contents, const std::string& path) {
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      throw InputError(path + ": cannot write: " + Reason());
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
}

}  // namespace

bool RemoveOnSignal(const std::string& path) {
  const std::string absolute = Absolute(path);
  if (absolute.size() + 1 > kSignalPathBytes) return false;
  InstallSignalHandlers();
  for (SignalSlot& slot : g_slots) {
    if (slot.used.load()) continue;
    std::memcpy(slot.path, absolute.c_str(), absolute.size() + 1);
    slot.used.store(true);
    return true;
  }
  return false;
}

void ForgetOnSignal(const std::string& path) {
  const std::string absolute = Absolute(path);
  for (SignalSlot& slot : g_slots) {
    if (slot.used.load() && absolute == slot.path) {
      slot.used.store(false);
      return;
    }
  }
}

bool StopOnSignal(pid_t child) {
  InstallSignalHandlers();
  for (std::atomic<pid_t>& slot : g_children) {
    pid_t empty = 0;
    if (slot.compare_exchange_strong(empty, child)) return true;
  }
  return false;
}

void ForgetChildOnSignal(pid_t child) {
  for (std::atomic<pid_t>& slot : g_children) {
    pid_t expected = child;
    if (slot.compare_exchange_strong(expected, 0)) return;
  }
}

OutputFiles::OutputFiles(const std::vector<std::string>& inputs) {
  for (const std::string& path : inputs) AddInput(path);
}

OutputFiles::~OutputFiles() { Discard(); }

void OutputFiles::AddInput(const std::string& path) {
  struct stat status {};
  if (::stat(path.c_str(), &status) == 0) inputs_.push_back({status.st_dev, status.st_ino, path});
}

void OutputFiles::Declare(const std::string& path) {
  if (path.empty()) throw InputError("an output path is empty");
  for (const Target& target : targets_) {
    if (target.path == path) {
      throw InputError(path + ": named twice as an output of this run");
    }
  }
  Target target;
  target.path = path;
  target.destination = path;
  struct stat link {};
  if (::lstat(path.c_str(), &link) != 0) {
    if (errno != ENOENT) throw InputError(path + ": cannot write: " + Reason());
    const fs::path folder =
        fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path(".");
    struct stat folder_status {};
    if (::stat(folder.c_str(), &folder_status) != 0 || !S_ISDIR(folder_status.st_mode)) {
      throw InputError(path + ": cannot write: its folder " + folder.string() +
                       " does not exist");
    }
    if (::access(folder.c_str(), W_OK | X_OK) != 0) {
      throw InputError(path + ": cannot write: its folder " + folder.string() +
                       " is not writable");
    }
    targets_.push_back(std::move(target));
    return;
  }
  struct stat status = link;
  if (S_ISLNK(link.st_mode)) {
    if (::stat(path.c_str(), &status) != 0) {
      throw InputError(path + ": a symbolic link to a file that does not exist; "
                       "give the link's target or remove the link");
    }
    std::error_code error;
    const fs::path resolved = fs::canonical(path, error);
    if (error) throw InputError(path + ": cannot resolve the symbolic link: " + error.message());
    target.destination = resolved.string();
  }
  if (S_ISDIR(status.st_mode)) throw InputError(path + ": is a folder, not a file");
  if (S_ISBLK(status.st_mode) || S_ISSOCK(status.st_mode)) {
    throw InputError(path + ": is a block device or a socket; gmaw writes only files, "
                     "character devices and FIFOs");
  }
  const bool regular = S_ISREG(status.st_mode);
  target.write_through = !regular;  // a character device or a FIFO
  if (regular || S_ISFIFO(status.st_mode)) {
    for (const Identity& input : inputs_) {
      if (input.device == status.st_dev && input.inode == status.st_ino) {
        throw InputError(path + ": is also an input of this run (" + input.path +
                         "); refusing to overwrite it");
      }
    }
    for (const Identity& output : outputs_) {
      if (output.device == status.st_dev && output.inode == status.st_ino) {
        throw InputError(path + ": is the same file as the output " + output.path);
      }
    }
    outputs_.push_back({status.st_dev, status.st_ino, path});
  }
  if (regular) {
    target.exists = true;
    target.mode = status.st_mode & 07777;
    target.owner = status.st_uid;
    target.group = status.st_gid;
  }
  targets_.push_back(std::move(target));
}

OutputFiles::Target& OutputFiles::Find(const std::string& path) {
  for (Target& target : targets_) {
    if (target.path == path) return target;
  }
  Declare(path);
  return targets_.back();
}

void OutputFiles::Stage(const std::string& path, std::string_view contents) {
  Stage(path, [contents](const ChunkSink& write) { write(contents); });
}

void OutputFiles::Stage(const std::string& path, const ChunkProducer& produce) {
  Target& target = Find(path);
  if (target.write_through) {
    target.contents.clear();
    produce([&target](std::string_view chunk) { target.contents.append(chunk); });
    target.staged = true;
    return;
  }
  if (!target.temporary.empty()) {
    ::unlink(target.temporary.c_str());
    ForgetOnSignal(target.temporary);
    target.temporary.clear();
  }
  const fs::path destination(target.destination);
  const fs::path folder = destination.has_parent_path() ? destination.parent_path() : fs::path(".");
  std::string temporary =
      (folder / ("." + destination.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(temporary.data());
  if (fd < 0) {
    throw InputError(path + ": cannot create a temporary file in " + folder.string() + ": " +
                     Reason());
  }
  RemoveOnSignal(temporary);
  target.temporary = temporary;
  try {
    produce([fd, &path](std::string_view chunk) { WriteAll(fd, chunk, path); });
    ::fchmod(fd, target.exists ? target.mode : NewFileMode());
    if (target.exists && ::geteuid() == 0) {
      // Ownership kept where the process may set it; a failure leaves the
      // new file the process's own, which is what an ordinary write gives.
      [[maybe_unused]] const int ignored = ::fchown(fd, target.owner, target.group);
    }
    if (::fsync(fd) != 0) throw InputError(path + ": cannot write: " + Reason());
  } catch (...) {
    ::close(fd);
    ::unlink(temporary.c_str());
    ForgetOnSignal(temporary);
    target.temporary.clear();
    throw;
  }
  if (::close(fd) != 0) {
    const std::string reason = Reason();
    ::unlink(temporary.c_str());
    ForgetOnSignal(temporary);
    target.temporary.clear();
    throw InputError(path + ": cannot write: " + reason);
  }
  target.staged = true;
}

void OutputFiles::Commit() {
  for (Target& target : targets_) {
    if (!target.staged || target.write_through) continue;
    if (std::rename(target.temporary.c_str(), target.destination.c_str()) != 0) {
      throw InputError(target.path + ": cannot replace: " + Reason());
    }
    ForgetOnSignal(target.temporary);
    target.temporary.clear();
  }
  for (Target& target : targets_) {
    if (!target.staged || !target.write_through) continue;
    // O_NONBLOCK: a FIFO without a reader is refused (ENXIO), not waited for.
    const int fd = ::open(target.destination.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
      throw InputError(target.path + ": cannot write" +
                       (errno == ENXIO ? std::string(": a FIFO with no reader")
                                       : ": " + Reason()));
    }
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    try {
      WriteAll(fd, target.contents, target.path);
    } catch (...) {
      ::close(fd);
      throw;
    }
    ::close(fd);
  }
  targets_.clear();
  outputs_.clear();
}

std::vector<std::string> OutputFiles::StagedPaths() const {
  std::vector<std::string> paths;
  for (const Target& target : targets_) {
    if (target.staged) paths.push_back(target.path);
  }
  return paths;
}

void OutputFiles::Discard() {
  for (Target& target : targets_) {
    if (target.temporary.empty()) continue;
    ::unlink(target.temporary.c_str());
    ForgetOnSignal(target.temporary);
    target.temporary.clear();
  }
}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  OutputFiles outputs;
  outputs.Stage(path, contents);
  outputs.Commit();
}

}  // namespace gmaw
