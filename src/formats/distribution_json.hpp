#pragma once

// A Distribution (core/distribution.hpp) as lasyn's JSON summaries store it: an object of
// count, mean, min, p5, p25, median, p75, p95 and max.
#include <nlohmann/json.hpp>

#include "core/distribution.hpp"
#include "formats/json_node.hpp"

namespace lasyn {

nlohmann::json to_json(const Distribution& d);
// Errors name the file and the field, as JsonNode's do.
Distribution read_distribution(const JsonNode& node);

}  // namespace lasyn
