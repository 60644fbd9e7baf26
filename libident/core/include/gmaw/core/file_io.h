#pragma once
// Files as the tools read them, and their digests. How the tools write
// their outputs (whole, together, or not at all) is output_files.h.

#include <string>
#include <string_view>

namespace gmaw {

// The whole file as bytes. Throws InputError naming the path, also for a
// FIFO, a device or a directory, which it refuses without blocking
// (input_file.h).
std::string ReadFile(const std::string& path);

// Lower-case hex SHA-256 of bytes, and of a file's contents.
std::string Sha256Hex(std::string_view bytes);
std::string Sha256OfFile(const std::string& path);

}  // namespace gmaw
