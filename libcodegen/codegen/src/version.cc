#include "gmaw/codegen/version.h"

namespace gmaw {

const char* ToolchainVersion() { return GMAW_VERSION; }

}  // namespace gmaw
