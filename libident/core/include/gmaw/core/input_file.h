#pragma once
// An input file opened so that no path can hang or mislead a reader: the
// open does not block (O_NONBLOCK: a FIFO with no writer would otherwise
// block open() forever), and anything but a regular file is refused with
// an InputError naming the path and what it is (a FIFO, a character or
// block device, a directory, a socket). gmaw reads its inputs whole, from
// files whose size it knows, and never waits for a writer.

#include <cstddef>
#include <string>

namespace gmaw {

class InputFile {
 public:
  // Opens `path` for reading. Throws InputError naming the path if it
  // cannot be opened or is not a regular file.
  explicit InputFile(const std::string& path);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  int fd() const { return fd_; }
  std::size_t size_bytes() const { return size_bytes_; }
  // Reads up to `capacity` bytes into `buffer`; 0 at the end of the file.
  // Throws InputError naming the path on a read error.
  std::size_t Read(char* buffer, std::size_t capacity);

 private:
  std::string path_;
  int fd_ = -1;
  std::size_t size_bytes_ = 0;
};

}  // namespace gmaw
