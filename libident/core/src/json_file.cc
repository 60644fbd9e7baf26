#include "gmaw/core/json_file.h"

#include <cmath>

#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"

namespace gmaw {
namespace {

const char* TypeName(const nlohmann::json& value) {
  return value.type_name();
}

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
  if (!value_->is_number_integer()) {
    Fail(std::string("expected an integer, found ") + value_->dump());
  }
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
  } catch (const nlohmann::json::parse_error& error) {
    // Turn the byte offset into a line and column.
    std::size_t line = 1, column = 1;
    const std::size_t end = std::min<std::size_t>(error.byte, text.size());
    for (std::size_t k = 0; k + 1 < end; ++k) {
      if (text[k] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw InputError(FileLocation(name, line, column) +
                     ": not valid JSON: " + error.what());
  }
  return document;
}

std::string DumpJson(const nlohmann::ordered_json& value) {
  return value.dump(2) + "\n";
}

}  // namespace gmaw
