// The data shipped in the source tree (data/), as the suites read it.
#pragma once

#include <string>

namespace gmaw::testing {

inline const std::string kData = std::string(GMAW_SOURCE_DIR) + "/data/";

}  // namespace gmaw::testing
