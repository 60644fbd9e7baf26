#pragma once
// The toolchain's version, as every tool prints it with --version and as
// generated files record it in their provenance.

namespace gmaw {

const char* ToolchainVersion();

}  // namespace gmaw
