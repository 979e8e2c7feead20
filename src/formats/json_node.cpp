#include "formats/json_node.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace lasyn {

JsonNode JsonNode::operator[](const char* key) const {
  if (!value_.is_object()) fail("must be an object");
  const auto it = value_.find(key);
  if (it == value_.end()) throw Error(file_, pointer_ + "/" + key + ": is missing");
  return JsonNode(*it, pointer_ + "/" + key, file_, document_);
}

std::optional<JsonNode> JsonNode::find(const char* key) const {
  if (!value_.is_object()) fail("must be an object");
  const auto it = value_.find(key);
  if (it == value_.end()) return std::nullopt;
  return JsonNode(*it, pointer_ + "/" + key, file_, document_);
}

std::vector<std::pair<std::string, JsonNode>> JsonNode::members() const {
  if (!value_.is_object()) fail("must be an object");
  std::vector<std::pair<std::string, JsonNode>> members;
  for (auto it = value_.begin(); it != value_.end(); ++it) {
    members.emplace_back(it.key(), JsonNode(*it, pointer_ + "/" + it.key(), file_, document_));
  }
  return members;
}

void JsonNode::only(std::initializer_list<const char*> keys) const {
  if (!value_.is_object()) fail("must be an object");
  for (auto it = value_.begin(); it != value_.end(); ++it) {
    const std::string& key = it.key();
    if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; })) {
      throw Error(file_, pointer_ + "/" + key + ": is not a field of " + document_);
    }
  }
}

std::vector<JsonNode> JsonNode::elements(std::ptrdiff_t size, const std::string& why) const {
  if (!value_.is_array()) fail("must be an array");
  if (size >= 0 && value_.size() != static_cast<std::size_t>(size)) {
    fail(fmt::format("has {} elements, expected {} {}", value_.size(), size, why));
  }
  std::vector<JsonNode> nodes;
  for (std::size_t i = 0; i < value_.size(); ++i) {
    nodes.emplace_back(value_[i], fmt::format("{}/{}", pointer_, i), file_, document_);
  }
  return nodes;
}

double JsonNode::number() const {
  if (!value_.is_number() || !std::isfinite(value_.get<double>())) fail("must be a finite number");
  return value_.get<double>();
}

double JsonNode::real() const {
  if (value_.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!value_.is_number()) fail("must be a number");
  return value_.get<double>();
}

std::size_t JsonNode::count() const {
  const double value = number();
  if (value != std::floor(value) || value < 0 || value > 9007199254740992.0)
    fail("must be a whole number, 0 or more");
  return static_cast<std::size_t>(value);
}

std::vector<double> JsonNode::reals() const {
  std::vector<double> values;
  for (const JsonNode& element : elements(-1, "")) values.push_back(element.real());
  return values;
}

std::vector<std::string> JsonNode::strings() const {
  std::vector<std::string> values;
  for (const JsonNode& element : elements(-1, "")) values.push_back(element.string());
  return values;
}

double JsonNode::positive() const {
  const double value = number();
  if (!(value > 0)) fail("must be positive");
  return value;
}

int JsonNode::integer() const {
  const double value = number();
  if (value != std::floor(value) || std::abs(value) > std::numeric_limits<int>::max())
    fail("must be a whole number");
  return static_cast<int>(value);
}

int JsonNode::integer(int low, int high) const {
  const int value = integer();
  if (value < low || value > high) {
    fail(fmt::format("must be between {} and {}", low, high));
  }
  return value;
}

std::string JsonNode::text() const {
  if (!value_.is_string() || value_.get_ref<const std::string&>().empty()) {
    fail("must be a non-empty string");
  }
  return value_.get<std::string>();
}

std::string JsonNode::string() const {
  if (!value_.is_string()) fail("must be a string");
  return value_.get<std::string>();
}

bool JsonNode::boolean() const {
  if (!value_.is_boolean()) fail("must be true or false");
  return value_.get<bool>();
}

void JsonNode::fail(const std::string& message) const {
  throw Error(file_, (pointer_.empty() ? "top level" : pointer_) + ": " + message);
}

}  // namespace lasyn
