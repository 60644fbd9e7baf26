#pragma once
// The message of the InputError a call throws, for tests that check what
// a refusal says: "(no error)" when it throws none.

#include <string>

#include "gmaw/core/errors.h"

namespace gmaw::testing {

template <typename Call>
std::string InputErrorOf(const Call& call) {
  try {
    call();
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

}  // namespace gmaw::testing
