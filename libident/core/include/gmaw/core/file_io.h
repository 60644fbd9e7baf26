#pragma once
// Files as the tools write them: whole or not at all. A tool that fails
// leaves every output it would have replaced as it was (INTERFACES.md), so
// every output goes to a temporary file beside its target and is renamed
// over it only once complete.

#include <string>
#include <string_view>

namespace gmaw {

// Writes `contents` to `path` atomically (temporary file in the same
// directory, fsync, rename). Throws InputError naming the path on failure;
// the previous file, if any, is then untouched.
void WriteFileAtomically(const std::string& path, std::string_view contents);

// The whole file as bytes. Throws InputError naming the path, also for a
// FIFO, a device or a directory, which it refuses without blocking
// (input_file.h).
std::string ReadFile(const std::string& path);

// Lower-case hex SHA-256 of bytes, and of a file's contents.
std::string Sha256Hex(std::string_view bytes);
std::string Sha256OfFile(const std::string& path);

}  // namespace gmaw
