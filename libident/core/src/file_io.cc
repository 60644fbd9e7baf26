#include "gmaw/core/file_io.h"

#include <openssl/evp.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <unistd.h>
#include <fcntl.h>
#include <sys/stat.h>

#include "gmaw/core/errors.h"
#include "gmaw/core/input_file.h"

namespace gmaw {

std::string FileLocation(const std::string& path, std::size_t line,
                         std::size_t column) {
  std::string location = path;
  if (line > 0) location += ":" + std::to_string(line);
  if (line > 0 && column > 0) location += ":" + std::to_string(column);
  return location;
}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path directory =
      target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string pattern =
      (directory / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0) {
    throw InputError(path + ": cannot create a temporary file in " +
                     directory.string() + ": " + std::strerror(errno));
  }
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      ::unlink(pattern.c_str());
      throw InputError(path + ": cannot write: " + reason);
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  // The file gets the permissions a plain open would give it.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(pattern.c_str());
    throw InputError(path + ": cannot write: " + reason);
  }
  if (std::rename(pattern.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(pattern.c_str());
    throw InputError(path + ": cannot replace: " + reason);
  }
}

std::string ReadFile(const std::string& path) {
  InputFile file(path);  // refuses a FIFO, a device or a directory
  std::string contents(file.size_bytes(), '\0');
  std::size_t filled = 0;
  while (true) {
    if (filled == contents.size()) contents.resize(contents.size() + 4096);  // it grew
    const std::size_t got = file.Read(contents.data() + filled, contents.size() - filled);
    if (got == 0) break;
    filled += got;
  }
  contents.resize(filled);
  return contents;
}

std::string Sha256Hex(std::string_view bytes) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest.data(), &length,
                 EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 failed");
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * length);
  for (unsigned int k = 0; k < length; ++k) {
    hex.push_back(kHex[digest[k] >> 4]);
    hex.push_back(kHex[digest[k] & 0xF]);
  }
  return hex;
}

std::string Sha256OfFile(const std::string& path) {
  return Sha256Hex(ReadFile(path));
}

}  // namespace gmaw
