#pragma once
// The keys a JSON object may hold. A format is extended by adding keys to
// its reader, so a key the reader does not know is most often a typing
// error ("overshoot_max" for nothing, "setling_band" for "settling_band"),
// and a value that silently stays at its default is worse than a refusal.
//
//   RejectUnknownKeys(node, {"settling_time_s", "settling_band", ...})
//
// throws InputError "file: $.short_circuit.overshoot_max: unknown key;
// did you mean \"settling_band\"? (known here: settling_time_s,
// settling_band, ...)". The suggestion is the known key nearest in edit
// distance (Levenshtein, case-insensitive; of equals, the one sharing the
// longest start with the key, then the first in the order given).

#include <cstddef>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>

#include "gmaw/core/json_file.h"

namespace gmaw {

// Levenshtein distance between `a` and `b`, ignoring ASCII case.
std::size_t KeyEditDistance(std::string_view a, std::string_view b);

// The member of `known` nearest to `key` (see above); "" for no keys.
std::string NearestKnownKey(std::string_view key,
                            std::initializer_list<std::string_view> known);
std::string NearestKnownKey(std::string_view key, std::span<const std::string_view> known);

// Throws InputError naming the first member of the object `node` that is
// not in `known` (its JSON path, the nearest known key). Does nothing for
// a value that is not an object (the reader's At() reports that).
void RejectUnknownKeys(const JsonNode& node,
                       std::initializer_list<std::string_view> known);
// The same with the known keys gathered at run time.
void RejectUnknownKeys(const JsonNode& node, std::span<const std::string_view> known);

}  // namespace gmaw
