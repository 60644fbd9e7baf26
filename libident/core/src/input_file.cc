#include "gmaw/core/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "gmaw/core/errors.h"

namespace gmaw {
namespace {

const char* KindOfFile(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

InputFile::InputFile(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw InputError(path + ": cannot open: " + std::strerror(errno));
  struct stat status {};
  if (::fstat(fd_, &status) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(fd_);
    throw InputError(path + ": cannot open: " + reason);
  }
  if (!S_ISREG(status.st_mode)) {
    ::close(fd_);
    throw InputError(path + ": " + KindOfFile(status.st_mode) +
                     ", not a regular file: inputs are read from regular files only");
  }
  // Reads of a regular file never block; clear the flag all the same, so
  // that the descriptor behaves as a plain open's would.
  const int flags = ::fcntl(fd_, F_GETFL);
  if (flags >= 0) ::fcntl(fd_, F_SETFL, flags & ~O_NONBLOCK);
  size_bytes_ = static_cast<std::size_t>(status.st_size);
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t InputFile::Read(char* buffer, std::size_t capacity) {
  while (true) {
    const ssize_t got = ::read(fd_, buffer, capacity);
    if (got >= 0) return static_cast<std::size_t>(got);
    if (errno == EINTR) continue;
    throw InputError(path_ + ": cannot read: " + std::strerror(errno));
  }
}

}  // namespace gmaw
