#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace lasyn {

// Parses a JSON document, or throws Error naming the file and the byte where it stops being
// JSON. The readers of lasyn's JSON files (corpus.json, model.json) start from here.
nlohmann::json parse_json_document(std::string_view text, const std::string& file);

}  // namespace lasyn
