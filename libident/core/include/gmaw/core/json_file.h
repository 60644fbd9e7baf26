#pragma once
// Reading the project's JSON files so that every complaint names the file
// and the JSON path of the offending value ("model.json: $.arc.parameters.
// E_ac_V: expected a number, found a string"), as INTERFACES.md asks.

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace gmaw {

// A number for a JSON document, which has no NaN or infinity: a value that
// is not finite (undetermined, never reached) is written as null.
inline nlohmann::ordered_json JsonNumber(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

// A view of one value inside a parsed JSON document, with its path.
// Cheap to copy; the document must outlive it.
class JsonNode {
 public:
  JsonNode(const nlohmann::json& value, std::string file, std::string path);

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  const nlohmann::json& json() const { return *value_; }

  bool Has(std::string_view key) const;
  // The member `key`; throws InputError if it is missing or this is not an
  // object.
  JsonNode At(std::string_view key) const;
  std::optional<JsonNode> Find(std::string_view key) const;
  // The k-th element of an array.
  JsonNode At(std::size_t index) const;
  std::size_t ArraySize() const;

  double Number() const;          // finite number
  double PositiveNumber() const;  // finite and > 0
  double NonNegativeNumber() const;
  // An integer written as one (2.5 and 2.0 are refused, not truncated),
  // in the range of long long; IntegerIn also in [min, max]. The message
  // names the accepted range, and a value beyond it is never wrapped.
  long long Integer() const;
  long long IntegerIn(long long min, long long max) const;
  bool Boolean() const;
  std::string String() const;
  // A finite number, or `fallback` when `key` is absent.
  double NumberOr(std::string_view key, double fallback) const;

  // Throws unless $.schema equals `expected` (a reader refuses a schema it
  // does not know, naming it).
  void RequireSchema(std::string_view expected) const;

  // Throws InputError "file: path: message".
  [[noreturn]] void Fail(const std::string& message) const;

 private:
  const nlohmann::json* value_;
  std::string file_;
  std::string path_;
};

// A parsed JSON file. Throws InputError with file, line and column and the
// JSON path of the offending value on a syntax error or on a number beyond
// the range of a double (1e400).
class JsonDocument {
 public:
  static JsonDocument Load(const std::string& path);
  static JsonDocument Parse(std::string_view text, const std::string& name);
  JsonNode root() const { return JsonNode(json_, file_, "$"); }
  const nlohmann::json& json() const { return json_; }
  const std::string& file() const { return file_; }
  // SHA-256 of the file's bytes as read.
  const std::string& sha256() const { return sha256_; }

 private:
  std::string file_;
  std::string sha256_;
  nlohmann::json json_;
};

// Serialises with a fixed layout (two-space indent, keys in insertion
// order as nlohmann::ordered_json keeps them, shortest round-trip numbers)
// so that the same inputs give byte-identical files; ends with a newline.
std::string DumpJson(const nlohmann::ordered_json& value);

}  // namespace gmaw
