#include "formats/distribution_json.hpp"

namespace lasyn {

nlohmann::json to_json(const Distribution& d) {
  return {{"count", d.count},   {"mean", d.mean}, {"min", d.min}, {"p5", d.p5},  {"p25", d.p25},
          {"median", d.median}, {"p75", d.p75},   {"p95", d.p95}, {"max", d.max}};
}

Distribution read_distribution(const JsonNode& node) {
  node.only({"count", "mean", "min", "p5", "p25", "median", "p75", "p95", "max"});
  Distribution d;
  d.count = node["count"].count();
  d.mean = node["mean"].real();
  d.min = node["min"].real();
  d.p5 = node["p5"].real();
  d.p25 = node["p25"].real();
  d.median = node["median"].real();
  d.p75 = node["p75"].real();
  d.p95 = node["p95"].real();
  d.max = node["max"].real();
  return d;
}

}  // namespace lasyn
