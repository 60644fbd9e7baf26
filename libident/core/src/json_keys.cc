#include "gmaw/core/json_keys.h"

#include <span>

#include <algorithm>
#include <cctype>
#include <vector>

namespace gmaw {

std::size_t KeyEditDistance(std::string_view a, std::string_view b) {
  const auto lower = [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  };
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitution = diagonal + (lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitution});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string NearestKnownKey(std::string_view key,
                            std::initializer_list<std::string_view> known) {
  return NearestKnownKey(key, std::span<const std::string_view>(known.begin(), known.size()));
}

std::string NearestKnownKey(std::string_view key, std::span<const std::string_view> known) {
  // Of equally distant keys, the one sharing the longest start with `key`
  // ("Ti" is as far from "Kp" as from "Ti_s").
  const auto common_start = [&](std::string_view candidate) {
    std::size_t n = 0;
    while (n < key.size() && n < candidate.size() &&
           std::tolower(static_cast<unsigned char>(key[n])) ==
               std::tolower(static_cast<unsigned char>(candidate[n]))) {
      ++n;
    }
    return n;
  };
  std::string_view best;
  std::size_t best_distance = 0;
  std::size_t best_start = 0;
  for (const std::string_view candidate : known) {
    const std::size_t distance = KeyEditDistance(key, candidate);
    const std::size_t start = common_start(candidate);
    if (best.empty() || distance < best_distance ||
        (distance == best_distance && start > best_start)) {
      best = candidate;
      best_distance = distance;
      best_start = start;
    }
  }
  return std::string(best);
}

void RejectUnknownKeys(const JsonNode& node,
                       std::initializer_list<std::string_view> known) {
  RejectUnknownKeys(node, std::span<const std::string_view>(known.begin(), known.size()));
}

void RejectUnknownKeys(const JsonNode& node, std::span<const std::string_view> known) {
  if (!node.json().is_object()) return;
  for (const auto& [name, value] : node.json().items()) {
    if (std::find(known.begin(), known.end(), std::string_view(name)) != known.end()) {
      continue;
    }
    std::string message = "unknown key";
    const std::string nearest = NearestKnownKey(name, known);
    if (!nearest.empty()) message += "; did you mean \"" + nearest + "\"?";
    message += " (known here:";
    const char* separator = " ";
    for (const std::string_view k : known) {
      message += separator;
      message += k;
      separator = ", ";
    }
    message += ")";
    node.At(name).Fail(message);
  }
}

}  // namespace gmaw
