#include "gmaw/core/json_file.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>
#include <utility>
#include <vector>

#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"

namespace gmaw {
namespace {

const char* TypeName(const nlohmann::json& value) {
  return value.type_name();
}

// A SAX handler that builds nothing but keeps the JSON path of the value
// being read, so that a document the parser refuses can be named down to
// the offending value ("$.arc.parameters.E_ac_V"). Used only once a parse
// has failed, to say where.
class JsonPathTracker {
 public:
  using json = nlohmann::json;

  bool null() { return Value(); }
  bool boolean(bool) { return Value(); }
  bool number_integer(json::number_integer_t) { return Value(); }
  bool number_unsigned(json::number_unsigned_t) { return Value(); }
  bool number_float(json::number_float_t, const json::string_t&) { return Value(); }
  bool string(json::string_t&) { return Value(); }
  bool binary(json::binary_t&) { return Value(); }
  bool start_object(std::size_t) {
    frames_.push_back({false, 0, {}});
    return true;
  }
  bool key(json::string_t& name) {
    frames_.back().key = name;
    frames_.back().has_key = true;
    return true;
  }
  bool end_object() { return End(); }
  bool start_array(std::size_t) {
    frames_.push_back({true, 0, {}});
    return true;
  }
  bool end_array() { return End(); }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception&) {
    error_byte_ = position;
    error_path_ = Path();
    return false;
  }

  std::size_t error_byte() const { return error_byte_; }
  const std::string& error_path() const { return error_path_; }

 private:
  struct Frame {
    bool array = false;
    std::size_t index = 0;  // of the element being read
    std::string key;        // of the member being read
    bool has_key = false;
  };

  bool Value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  bool End() {
    frames_.pop_back();
    return Value();
  }
  std::string Path() const {
    std::string path = "$";
    for (const Frame& frame : frames_) {
      if (frame.array) {
        path += "[" + std::to_string(frame.index) + "]";
      } else if (frame.has_key) {
        path += "." + frame.key;
      }
    }
    return path;
  }

  std::vector<Frame> frames_;
  std::size_t error_byte_ = 0;
  std::string error_path_ = "$";
};

// Line and column (1-based) of the byte at `offset` (nlohmann counts the
// bytes read, the offending one included).
std::pair<std::size_t, std::size_t> LineAndColumn(std::string_view text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  const std::size_t end = std::min<std::size_t>(offset, text.size());
  for (std::size_t k = 0; k + 1 < end; ++k) {
    if (text[k] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

// nlohmann's "number overflow" (out_of_range.406).
constexpr int kNumberOverflowId = 406;

}  // namespace

JsonNode::JsonNode(const nlohmann::json& value, std::string file,
                   std::string path)
    : value_(&value), file_(std::move(file)), path_(std::move(path)) {}

void JsonNode::Fail(const std::string& message) const {
  throw InputError(file_ + ": " + path_ + ": " + message);
}

bool JsonNode::Has(std::string_view key) const {
  return value_->is_object() && value_->contains(key);
}

JsonNode JsonNode::At(std::string_view key) const {
  if (!value_->is_object()) {
    Fail(std::string("expected an object, found ") + TypeName(*value_));
  }
  const auto it = value_->find(key);
  if (it == value_->end()) {
    throw InputError(file_ + ": " + path_ + "." + std::string(key) +
                     ": missing");
  }
  return JsonNode(*it, file_, path_ + "." + std::string(key));
}

std::optional<JsonNode> JsonNode::Find(std::string_view key) const {
  if (!Has(key)) return std::nullopt;
  return At(key);
}

JsonNode JsonNode::At(std::size_t index) const {
  if (!value_->is_array()) {
    Fail(std::string("expected an array, found ") + TypeName(*value_));
  }
  if (index >= value_->size()) {
    Fail("expected at least " + std::to_string(index + 1) + " elements, found " +
         std::to_string(value_->size()));
  }
  return JsonNode((*value_)[index], file_,
                  path_ + "[" + std::to_string(index) + "]");
}

std::size_t JsonNode::ArraySize() const {
  if (!value_->is_array()) {
    Fail(std::string("expected an array, found ") + TypeName(*value_));
  }
  return value_->size();
}

double JsonNode::Number() const {
  if (!value_->is_number()) {
    Fail(std::string("expected a number, found ") + TypeName(*value_));
  }
  const double number = value_->get<double>();
  if (!std::isfinite(number)) Fail("expected a finite number");
  return number;
}

double JsonNode::PositiveNumber() const {
  const double number = Number();
  if (!(number > 0)) {
    Fail("expected a positive number, found " + value_->dump());
  }
  return number;
}

double JsonNode::NonNegativeNumber() const {
  const double number = Number();
  if (number < 0) Fail("expected a number >= 0, found " + value_->dump());
  return number;
}

long long JsonNode::Integer() const {
  return IntegerIn(std::numeric_limits<long long>::min(),
                   std::numeric_limits<long long>::max());
}

long long JsonNode::IntegerIn(long long min, long long max) const {
  const std::string range =
      "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!value_->is_number_integer()) {
    Fail("expected " + range + ", found " + value_->dump());
  }
  // Compared in the type the parser kept it in: no wrap-around of a value
  // beyond the range of long long.
  const bool in_range =
      value_->is_number_unsigned()
          ? (max >= 0 && value_->get<std::uint64_t>() <= static_cast<std::uint64_t>(max) &&
             (min <= 0 || value_->get<std::uint64_t>() >= static_cast<std::uint64_t>(min)))
          : (value_->get<std::int64_t>() >= min && value_->get<std::int64_t>() <= max);
  if (!in_range) Fail("expected " + range + ", found " + value_->dump());
  return value_->get<long long>();
}

bool JsonNode::Boolean() const {
  if (!value_->is_boolean()) {
    Fail(std::string("expected true or false, found ") + TypeName(*value_));
  }
  return value_->get<bool>();
}

std::string JsonNode::String() const {
  if (!value_->is_string()) {
    Fail(std::string("expected a string, found ") + TypeName(*value_));
  }
  return value_->get<std::string>();
}

double JsonNode::NumberOr(std::string_view key, double fallback) const {
  const auto node = Find(key);
  return node ? node->Number() : fallback;
}

void JsonNode::RequireSchema(std::string_view expected) const {
  const std::string schema = At("schema").String();
  if (schema != expected) {
    throw InputError(file_ + ": $.schema: unknown schema \"" + schema +
                     "\", expected \"" + std::string(expected) + "\"");
  }
}

JsonDocument JsonDocument::Load(const std::string& path) {
  const std::string text = ReadFile(path);
  JsonDocument document = Parse(text, path);
  return document;
}

JsonDocument JsonDocument::Parse(std::string_view text,
                                 const std::string& name) {
  JsonDocument document;
  document.file_ = name;
  document.sha256_ = Sha256Hex(text);
  try {
    document.json_ = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::exception& error) {
    // A syntax error (parse_error) or a number beyond the range of a
    // double (out_of_range 406, "1e400"): read again to find the JSON path
    // of the value, and name it with its line and column.
    JsonPathTracker tracker;
    nlohmann::json::sax_parse(text.begin(), text.end(), &tracker);
    const auto [line, column] = LineAndColumn(text, tracker.error_byte());
    const std::string where = FileLocation(name, line, column) + ": " + tracker.error_path();
    if (error.id == kNumberOverflowId) {
      throw InputError(where + ": a number beyond the range of a double (its magnitude must "
                       "be at most 1.7976931348623157e308): " + error.what());
    }
    throw InputError(where + ": not valid JSON: " + error.what());
  }
  return document;
}

std::string DumpJson(const nlohmann::ordered_json& value) {
  return value.dump(2) + "\n";
}

}  // namespace gmaw
