#pragma once

// One value of a parsed JSON document together with its JSON pointer (RFC 6901, e.g.
// /pca/basis/3/1), so that every complaint of a reader names the file and the exact field.
// The readers of lasyn's own JSON files (model.json of each modality) walk their documents
// with it.

#include <cstddef>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lasyn {

class JsonNode {
 public:
  // `document` names the kind of file in errors about unknown fields ("a visual model").
  JsonNode(const nlohmann::json& value, std::string pointer, const std::string& file,
           const char* document)
      : value_(value), pointer_(std::move(pointer)), file_(file), document_(document) {}

  // The member `key`; Error if this is not an object or the member is missing.
  JsonNode operator[](const char* key) const;
  // The member `key` if present (Error if this is not an object), for fields with defaults.
  std::optional<JsonNode> find(const char* key) const;
  // Refuses members other than `keys`: a misspelt field would otherwise go unnoticed.
  void only(std::initializer_list<const char*> keys) const;
  // The elements of an array, which must number `size` unless size is negative; `why` ends the
  // error message ("(one per marker coordinate)").
  std::vector<JsonNode> elements(std::ptrdiff_t size, const std::string& why) const;
  double number() const;                 // a finite number
  double real() const;                   // a number, or null (how NaN is written) as NaN
  std::size_t count() const;             // a whole number >= 0
  double positive() const;               // a finite number > 0
  int integer() const;                   // a whole number that fits an int
  int integer(int low, int high) const;  // a whole number in [low, high]
  std::string text() const;              // a non-empty string
  std::string string() const;            // any string, empty too
  bool boolean() const;                  // true or false
  bool is_object() const { return value_.is_object(); }
  // The members of an object, by name.
  std::vector<std::pair<std::string, JsonNode>> members() const;
  // An array of numbers (null as NaN) or of strings, of any length.
  std::vector<double> reals() const;
  std::vector<std::string> strings() const;
  [[noreturn]] void fail(const std::string& message) const;

 private:
  const nlohmann::json& value_;
  std::string pointer_;
  const std::string& file_;
  const char* document_;
};

}  // namespace lasyn
