#include "formats/visual_summary_file.hpp"

#include "core/files.hpp"
#include "formats/distribution_json.hpp"
#include "formats/json_document.hpp"
#include "formats/json_node.hpp"

namespace lasyn {
namespace {

constexpr std::array<const char*, 3> kClasses{"N", "B", "L"};

nlohmann::json truth_json(const VisualTruthSummary& t) {
  nlohmann::json confusion = nlohmann::json::array();
  for (const auto& row : t.confusion) confusion.push_back(row);
  return {{"frames", t.frames},
          {"agreement", t.agreement},
          {"confusion", confusion},
          {"reference_boundaries", t.reference_boundaries},
          {"found_boundaries", t.found_boundaries},
          {"unmatched_boundaries", t.unmatched_boundaries},
          {"boundaries_within_100ms", t.boundaries_within_100ms},
          {"boundaries_within_50ms", t.boundaries_within_50ms},
          {"boundary_offset_seconds", to_json(t.boundary_offset_seconds)}};
}

VisualTruthSummary read_truth(const JsonNode& node) {
  node.only({"frames", "agreement", "confusion", "reference_boundaries", "found_boundaries",
             "unmatched_boundaries", "boundaries_within_100ms", "boundaries_within_50ms",
             "boundary_offset_seconds"});
  VisualTruthSummary t;
  t.frames = node["frames"].count();
  t.agreement = node["agreement"].real();
  const std::vector<JsonNode> rows = node["confusion"].elements(3, "(truth N, B, L)");
  for (int r = 0; r < 3; ++r) {
    const std::vector<JsonNode> row = rows[r].elements(3, "(found N, B, L)");
    for (int f = 0; f < 3; ++f) t.confusion[r][f] = row[f].count();
  }
  t.reference_boundaries = node["reference_boundaries"].count();
  t.found_boundaries = node["found_boundaries"].count();
  t.unmatched_boundaries = node["unmatched_boundaries"].count();
  t.boundaries_within_100ms = node["boundaries_within_100ms"].real();
  t.boundaries_within_50ms = node["boundaries_within_50ms"].real();
  t.boundary_offset_seconds = read_distribution(node["boundary_offset_seconds"]);
  return t;
}

VisualClassSummary read_class(const JsonNode& node) {
  node.only({"component", "spread_cm2", "magnitude_cm", "frames"});
  return {node["component"].integer(0, 2), node["spread_cm2"].real(), node["magnitude_cm"].real(),
          node["frames"].count()};
}

void read_pca(const JsonNode& node, VisualPrepareSummary& s) {
  node.only({"components", "variance_kept", "cumulative_contribution", "rmse_cm"});
  s.components = node["components"].integer(1, 1 << 20);
  s.variance_kept = node["variance_kept"].real();
  s.cumulative_contribution = node["cumulative_contribution"].reals();
  s.rmse_cm = node["rmse_cm"].reals();
}

void read_gmm(const JsonNode& node, VisualPrepareSummary& s) {
  node.only(
      {"restart", "converged", "iterations", "mean_log_likelihood", "restart_log_likelihoods"});
  s.gmm_restart = node["restart"].integer();
  s.gmm_converged = node["converged"].boolean();
  s.gmm_iterations = node["iterations"].count();
  s.gmm_mean_log_likelihood = node["mean_log_likelihood"].real();
  s.restart_log_likelihoods = node["restart_log_likelihoods"].reals();
}

}  // namespace

nlohmann::json visual_summary_json(const VisualPrepareSummary& s) {
  nlohmann::json classes = nlohmann::json::object();
  for (int c = 0; c < 3; ++c) {
    const VisualClassSummary& k = s.classes[c];
    classes[kClasses[c]] = {{"component", k.component},
                            {"spread_cm2", k.spread_cm2},
                            {"magnitude_cm", k.magnitude_cm},
                            {"frames", k.frames}};
  }
  nlohmann::json j = {{"corpus", s.corpus},
                      {"frames", s.frames},
                      {"utterances", s.utterances},
                      {"pca",
                       {{"components", s.components},
                        {"variance_kept", s.variance_kept},
                        {"cumulative_contribution", s.cumulative_contribution},
                        {"rmse_cm", s.rmse_cm}}},
                      {"gmm",
                       {{"restart", s.gmm_restart},
                        {"converged", s.gmm_converged},
                        {"iterations", s.gmm_iterations},
                        {"mean_log_likelihood", s.gmm_mean_log_likelihood},
                        {"restart_log_likelihoods", s.restart_log_likelihoods}}},
                      {"classes", classes},
                      {"min_segment_frames", s.min_segment_frames},
                      {"left_out_of_training", s.left_out_of_training},
                      {"warnings", s.warnings}};
  if (s.truth) j["truth"] = truth_json(*s.truth);
  return j;
}

VisualPrepareSummary parse_visual_summary(std::string_view text, const std::string& file) {
  const nlohmann::json document = parse_json_document(text, file);
  const JsonNode root(document, "", file, "a visual summary");
  root.only({"corpus", "frames", "utterances", "pca", "gmm", "classes", "min_segment_frames",
             "left_out_of_training", "warnings", "truth"});
  VisualPrepareSummary s;
  s.corpus = root["corpus"].string();
  s.frames = root["frames"].count();
  s.utterances = root["utterances"].count();
  read_pca(root["pca"], s);
  read_gmm(root["gmm"], s);
  const JsonNode classes = root["classes"];
  classes.only({"N", "B", "L"});
  for (int c = 0; c < 3; ++c) s.classes[c] = read_class(classes[kClasses[c]]);
  s.min_segment_frames = root["min_segment_frames"].integer();
  s.left_out_of_training = root["left_out_of_training"].strings();
  s.warnings = root["warnings"].strings();
  if (const auto truth = root.find("truth")) s.truth = read_truth(*truth);
  return s;
}

void write_visual_summary(const std::filesystem::path& path, const VisualPrepareSummary& summary) {
  write_file(path, visual_summary_json(summary).dump(2) + "\n");
}

VisualPrepareSummary read_visual_summary(const std::filesystem::path& path) {
  return parse_visual_summary(read_file(path), path.string());
}

}  // namespace lasyn
