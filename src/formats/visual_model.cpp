#include "formats/visual_model.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <span>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/text_lines.hpp"
#include "formats/json_document.hpp"
#include "formats/json_node.hpp"

namespace lasyn {
namespace {

using nlohmann::json;
using Node = JsonNode;

// Tolerances for values computed in floating point before they were written.
constexpr double kWeightSumTolerance = 1e-9;
constexpr double kSymmetryTolerance = 1e-9;  // relative to the matrix's largest entry
constexpr double kRotationTolerance = 1e-9;
// An eigen-solver returns the zero variances of a rank-deficient covariance (markers that never
// move relative to the head) as rounding noise, possibly negative: this much, relative to the
// largest eigenvalue, is accepted.
constexpr double kEigenvalueTolerance = 1e-9;

// The observation layout HTS trains on (see the header); written for readers of the file and
// checked on reading, so that a model made for another layout is refused.
constexpr double kStaticWindow[] = {1}, kDeltaWindow[] = {-0.5, 0, 0.5},
                 kAccelerationWindow[] = {1, -2, 1};
constexpr std::array<std::span<const double>, 3> kWindows = {kStaticWindow, kDeltaWindow,
                                                             kAccelerationWindow};

Eigen::VectorXd vector(const Node& node, std::ptrdiff_t size, const std::string& why) {
  const std::vector<Node> items = node.elements(size, why);
  Eigen::VectorXd v(static_cast<Eigen::Index>(items.size()));
  for (std::size_t i = 0; i < items.size(); ++i)
    v(static_cast<Eigen::Index>(i)) = items[i].number();
  return v;
}

// A matrix as an array of rows; a negative `cols` takes the first row's length.
Eigen::MatrixXd matrix(const Node& node, std::ptrdiff_t rows, const std::string& rows_why,
                       std::ptrdiff_t cols, const std::string& cols_why) {
  const std::vector<Node> items = node.elements(rows, rows_why);
  Eigen::MatrixXd m;
  for (std::size_t r = 0; r < items.size(); ++r) {
    const Eigen::VectorXd row =
        vector(items[r], r == 0 ? cols : m.cols(), r == 0 ? cols_why : "(as the first row)");
    if (r == 0) m.resize(static_cast<Eigen::Index>(items.size()), row.size());
    // Rows of no columns are left alone: an empty matrix has no data to take a row of.
    if (m.cols() > 0) m.row(static_cast<Eigen::Index>(r)) = row.transpose();
  }
  return m;
}

std::vector<std::string> unique_names(const Node& node) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const Node& item : node.elements(-1, "")) {
    names.push_back(item.text());
    if (!seen.insert(names.back()).second) item.fail("repeats \"" + names.back() + "\"");
  }
  if (names.empty()) node.fail("must not be empty");
  return names;
}

std::string number_text(double value) {
  std::string text = format_double(value);
  // Without a fraction or exponent, JSON readers take an integer and "-0" loses its sign.
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

void check_eigenvalues(const Node& node, const Eigen::VectorXd& values) {
  const double tolerance = kEigenvalueTolerance * std::max(values(0), 0.0);
  const std::vector<Node> items = node.elements(values.size(), "");
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const Node& item = items[static_cast<std::size_t>(i)];
    if (values(i) < -tolerance) item.fail("eigenvalue " + number_text(values(i)) + " is negative");
    if (i > 0 && values(i) > values(i - 1)) {
      item.fail("eigenvalues must not increase (" + number_text(values(i - 1)) + " then " +
                number_text(values(i)) + ")");
    }
  }
}

void parse_pca(const Node& pca, int dims, VisualModel& m) {
  pca.only({"mean", "basis", "eigenvalues"});
  const std::string per_dimension = "(one per marker coordinate)";
  m.pca_mean = vector(pca["mean"], dims, per_dimension);
  m.pca_basis = matrix(pca["basis"], dims, per_dimension, -1, "");
  if (m.pca_basis.cols() < 1 || m.pca_basis.cols() > dims) {
    pca["basis"].fail(
        fmt::format("must have between 1 and {} columns, not {}", dims, m.pca_basis.cols()));
  }
  m.pca_eigenvalues = vector(pca["eigenvalues"], dims, per_dimension);
  check_eigenvalues(pca["eigenvalues"], m.pca_eigenvalues);
}

void parse_head(const Node& head, VisualModel& m) {
  head.only({"reference_rotation"});
  const Node node = head["reference_rotation"];
  m.head_reference = matrix(node, 3, "(a 3 x 3 rotation)", 3, "(a 3 x 3 rotation)");
  const double error =
      (m.head_reference.transpose() * m.head_reference - Eigen::Matrix3d::Identity())
          .cwiseAbs()
          .maxCoeff();
  if (error > kRotationTolerance) {
    node.fail("is not orthonormal (R^T R differs from I by " + number_text(error) + ")");
  }
  const double det = m.head_reference.determinant();
  if (std::abs(det - 1) > kRotationTolerance) {
    node.fail("has determinant " + number_text(det) + ", not +1: a reflection, not a rotation");
  }
}

void check_covariance(const Node& node, const Eigen::MatrixXd& c) {
  const double scale = c.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < c.rows(); ++i) {
    for (Eigen::Index j = 0; j < i; ++j) {
      if (std::abs(c(i, j) - c(j, i)) > kSymmetryTolerance * scale) {
        node.fail(fmt::format("is not symmetric (entries {},{} and {},{} differ)", i, j, j, i));
      }
    }
  }
  if (Eigen::LLT<Eigen::MatrixXd>(c).info() != Eigen::Success) {
    node.fail("is not positive definite");
  }
}

void parse_gmm(const Node& gmm, int k, VisualModel& m) {
  gmm.only({"classes", "weights", "means", "covariances"});
  m.gmm_classes = unique_names(gmm["classes"]);
  const auto count = static_cast<std::ptrdiff_t>(m.gmm_classes.size());
  const std::string per_class = "(one per class)";
  m.gmm_weights = vector(gmm["weights"], count, per_class);
  const std::vector<Node> weights = gmm["weights"].elements(count, per_class);
  for (Eigen::Index i = 0; i < m.gmm_weights.size(); ++i) {
    if (!(m.gmm_weights(i) > 0 && m.gmm_weights(i) <= 1)) {
      weights[static_cast<std::size_t>(i)].fail("must be in (0, 1]");
    }
  }
  if (std::abs(m.gmm_weights.sum() - 1) > kWeightSumTolerance) {
    gmm["weights"].fail("must sum to 1, not " + number_text(m.gmm_weights.sum()));
  }
  m.gmm_means = matrix(gmm["means"], count, per_class, k, "(one per PCA component)");
  m.gmm_covariances.clear();
  for (const Node& item : gmm["covariances"].elements(count, per_class)) {
    const std::string square = "(k x k for k PCA components)";
    m.gmm_covariances.push_back(matrix(item, k, square, k, square));
    check_covariance(item, m.gmm_covariances.back());
  }
}

void check_observation(const Node& observation, int k) {
  observation.only({"streams", "windows"});
  const std::vector<Node> streams = observation["streams"].elements(2, "(face, head)");
  for (const auto& [index, name, size] : {std::tuple{0, "face", k}, {1, "head", 6}}) {
    const Node& stream = streams[static_cast<std::size_t>(index)];
    stream.only({"name", "static"});
    if (stream["name"].text() != name) stream["name"].fail(std::string("must be \"") + name + "\"");
    if (stream["static"].number() != size) {
      stream["static"].fail(fmt::format("must be {}", size));
    }
  }
  const std::vector<Node> windows =
      observation["windows"].elements(3, "(static, delta and delta-delta)");
  for (std::size_t w = 0; w < windows.size(); ++w) {
    const Eigen::VectorXd window =
        vector(windows[w], static_cast<std::ptrdiff_t>(kWindows[w].size()), "(HTS's window)");
    if (!std::equal(window.begin(), window.end(), kWindows[w].begin())) {
      windows[w].fail("is not HTS's window (lasyn models static, delta and delta-delta)");
    }
  }
}

VisualModel parse_root(const Node& root) {
  root.only({"format", "version", "frame_rate", "units", "min_segment_seconds", "markers",
             "neutral", "pca", "head", "gmm", "observation"});
  if (root["format"].text() != kVisualModelFormat) {
    root["format"].fail("must be \"" + std::string(kVisualModelFormat) + "\"");
  }
  if (root["version"].number() != kVisualModelVersion) {
    root["version"].fail(
        fmt::format("unsupported version (this lasyn reads version {})", kVisualModelVersion));
  }
  VisualModel m;
  m.frame_rate = root["frame_rate"].positive();
  m.units = root["units"].text();
  if (m.units != "cm" && m.units != "mm" && m.units != "m") {
    root["units"].fail("must be cm, mm or m");
  }
  m.min_segment_seconds = root["min_segment_seconds"].number();
  if (m.min_segment_seconds < 0) root["min_segment_seconds"].fail("must not be negative");
  m.markers = unique_names(root["markers"]);
  const auto dims = static_cast<int>(3 * m.markers.size());
  m.neutral = vector(root["neutral"], dims, "(3 per marker)");
  parse_pca(root["pca"], dims, m);
  parse_head(root["head"], m);
  parse_gmm(root["gmm"], m.components(), m);
  check_observation(root["observation"], m.components());
  return m;
}

std::string quoted(const std::string& text) {
  try {
    return json(text).dump();
  } catch (const json::type_error&) {
    throw Error("visual model: name \"" +
                json(text).dump(-1, ' ', false, json::error_handler_t::replace) +
                "\" is not valid UTF-8");
  }
}

template <typename Values>
std::string row(const Values& values) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    out += (i ? ", " : "") + number_text(values(i));
  }
  return out + "]";
}

std::string names(const std::vector<std::string>& list) {
  std::string out = "[";
  for (std::size_t i = 0; i < list.size(); ++i) out += (i ? ", " : "") + quoted(list[i]);
  return out + "]";
}

// A matrix one row per line, so that the file stays readable and diffable.
std::string rows(const Eigen::MatrixXd& m, const std::string& indent) {
  if (m.rows() == 0) return "[]";
  std::string out = "[\n";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    out += indent + "  " + row(m.row(r)) + (r + 1 < m.rows() ? ",\n" : "\n");
  }
  return out + indent + "]";
}

std::string covariances(const std::vector<Eigen::MatrixXd>& list) {
  if (list.empty()) return "[]";
  std::string out = "[\n";
  for (std::size_t i = 0; i < list.size(); ++i) {
    out += "      " + rows(list[i], "      ") + (i + 1 < list.size() ? ",\n" : "\n");
  }
  return out + "    ]";
}

std::string windows_text() {
  std::string out = "[";
  for (std::size_t w = 0; w < kWindows.size(); ++w) {
    out +=
        (w ? ", " : "") + row(Eigen::Map<const Eigen::VectorXd>(
                              kWindows[w].data(), static_cast<Eigen::Index>(kWindows[w].size())));
  }
  return out + "]";
}

}  // namespace

VisualModel parse_visual_model(std::string_view text, const std::string& file) {
  const json root = parse_json_document(text, file);
  return parse_root(Node(root, "", file, "a visual model"));
}

VisualModel read_visual_model(const std::filesystem::path& path) {
  return parse_visual_model(read_file(path), path.string());
}

std::string format_visual_model(const VisualModel& m) {
  const int k = m.components();
  std::string out = "{\n";
  out += "  \"format\": " + quoted(std::string(kVisualModelFormat)) + ",\n";
  out += fmt::format("  \"version\": {},\n", kVisualModelVersion);
  out += "  \"frame_rate\": " + number_text(m.frame_rate) + ",\n";
  out += "  \"units\": " + quoted(m.units) + ",\n";
  out += "  \"min_segment_seconds\": " + number_text(m.min_segment_seconds) + ",\n";
  out += "  \"markers\": " + names(m.markers) + ",\n";
  out += "  \"neutral\": " + row(m.neutral) + ",\n";
  out += "  \"pca\": {\n";
  out += "    \"mean\": " + row(m.pca_mean) + ",\n";
  out += "    \"eigenvalues\": " + row(m.pca_eigenvalues) + ",\n";
  out += "    \"basis\": " + rows(m.pca_basis, "    ") + "\n";
  out += "  },\n";
  out += "  \"head\": {\n";
  out += "    \"reference_rotation\": " + rows(m.head_reference, "    ") + "\n";
  out += "  },\n";
  out += "  \"gmm\": {\n";
  out += "    \"classes\": " + names(m.gmm_classes) + ",\n";
  out += "    \"weights\": " + row(m.gmm_weights) + ",\n";
  out += "    \"means\": " + rows(m.gmm_means, "    ") + ",\n";
  out += "    \"covariances\": " + covariances(m.gmm_covariances) + "\n";
  out += "  },\n";
  out += "  \"observation\": {\n";
  out += fmt::format(
      "    \"streams\": [{{\"name\": \"face\", \"static\": {}}}, {{\"name\": \"head\", "
      "\"static\": 6}}],\n",
      k);
  out += "    \"windows\": " + windows_text() + "\n";
  out += "  }\n";
  return out + "}\n";
}

void write_visual_model(const std::filesystem::path& path, const VisualModel& model) {
  const std::string text = format_visual_model(model);
  // A model that would not read back is a bug upstream: refuse it before it reaches the disk.
  parse_visual_model(text, path.string());
  write_file(path, text);
}

}  // namespace lasyn
