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
