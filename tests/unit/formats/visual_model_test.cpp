#include "formats/visual_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/files.hpp"
#include "tests/support/command.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::missing_programs;
using testing_support::oracle_missing;
using testing_support::run_checked;
using testing_support::ScratchDir;
using testing_support::shell_quoted;

using nlohmann::json;
using ::testing::HasSubstr;

// Three markers (9 dimensions), two components, three classes: small, but every field has
// values that a sloppy writer would not round-trip (thirds, -0, subnormals, huge exponents).
VisualModel small_model() {
  VisualModel m;
  m.frame_rate = 100;
  m.units = "mm";
  m.markers = {"Chin", "LeftMouth", "Nose \"tip\""};
  m.neutral.resize(9);
  m.neutral << 1.0 / 3, -0.0, 5e-324, 1e300, -2.5, 12, 0.1, 1152921504606846976.0, -7e-5;
  m.pca_mean = Eigen::VectorXd::LinSpaced(9, -1, 1) / 7;
  m.pca_basis.resize(9, 2);
  for (int r = 0; r < 9; ++r) {
    m.pca_basis(r, 0) = std::sin(0.3 * r + 0.1) / 3;
    m.pca_basis(r, 1) = std::cos(0.7 * r) / 3;
  }
  m.pca_eigenvalues.resize(9);
  m.pca_eigenvalues << 4.5, 2.25, 1.0 / 3, 0.1, 0.01, 1e-5, 1e-9, 0, -1e-15;
  m.head_reference = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  m.gmm_classes = {"B", "N", "L"};
  m.gmm_weights = Eigen::Vector3d(0.2, 0.5, 0.3);
  m.gmm_means.resize(3, 2);
  m.gmm_means << -1.0 / 3, 2, 0, 0.125, 1e-3, -4;
  for (int c = 0; c < 3; ++c) {
    Eigen::Matrix2d cov;
    cov << 1.0 + c / 3.0, 0.1 * c - 0.05, 0.1 * c - 0.05, 0.7 / (c + 1);
    m.gmm_covariances.push_back(cov);
  }
  m.min_segment_seconds = 0.05;
  return m;
}

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a.data()[i]) != std::bit_cast<std::uint64_t>(b.data()[i])) {
      return false;
    }
  }
  return true;
}

void expect_same(const VisualModel& a, const VisualModel& b) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.frame_rate), std::bit_cast<std::uint64_t>(b.frame_rate));
  EXPECT_EQ(a.units, b.units);
  EXPECT_EQ(a.markers, b.markers);
  EXPECT_TRUE(same_bits(a.neutral, b.neutral));
  EXPECT_TRUE(same_bits(a.pca_mean, b.pca_mean));
  EXPECT_TRUE(same_bits(a.pca_basis, b.pca_basis));
  EXPECT_TRUE(same_bits(a.pca_eigenvalues, b.pca_eigenvalues));
  EXPECT_TRUE(same_bits(a.head_reference, b.head_reference));
  EXPECT_TRUE(same_bits(a.gmm_weights, b.gmm_weights));
  EXPECT_TRUE(same_bits(a.gmm_means, b.gmm_means));
  ASSERT_EQ(a.gmm_covariances.size(), b.gmm_covariances.size());
  for (std::size_t i = 0; i < a.gmm_covariances.size(); ++i) {
    EXPECT_TRUE(same_bits(a.gmm_covariances[i], b.gmm_covariances[i])) << i;
  }
  EXPECT_EQ(a.gmm_classes, b.gmm_classes);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.min_segment_seconds),
            std::bit_cast<std::uint64_t>(b.min_segment_seconds));
}

TEST(VisualModel, RoundTripsBitForBit) {
  const VisualModel m = small_model();
  const std::string text = format_visual_model(m);
  const VisualModel back = parse_visual_model(text, "m.json");
  expect_same(back, m);
  EXPECT_EQ(back.components(), 2);
  EXPECT_EQ(back.dimensions(), 9);
  EXPECT_EQ(back.static_size(), 8);
  EXPECT_EQ(format_visual_model(back), text);
}

TEST(VisualModel, PythonReadsTheSameDoubles) {
  if (oracle_missing(missing_programs({"/usr/bin/python3"}))) return;
  const VisualModel m = small_model();
  const ScratchDir dir("visual_model");
  const auto path = dir / "model.json";
  write_visual_model(path, m);
  const std::string command =
      "/usr/bin/python3 -c 'import json, struct, sys\n"
      "d = json.load(open(sys.argv[1]))\n"
      "for v in d[\"neutral\"] + d[\"pca\"][\"basis\"][4] + d[\"gmm\"][\"covariances\"][2][1]:\n"
      "  print(struct.pack(\"<d\", v).hex())\n"
      "print(d[\"markers\"][2], d[\"observation\"][\"streams\"][0][\"static\"])' " +
      shell_quoted(path.string());
  const std::string out = run_checked(command);

  auto little_endian_hex = [](double v) {
    const auto bits = std::bit_cast<std::uint64_t>(v);
    char text[17];
    for (int i = 0; i < 8; ++i)
      std::snprintf(text + 2 * i, 3, "%02x", unsigned(bits >> (8 * i) & 0xff));
    return std::string(text) + "\n";
  };
  std::string expected;
  for (double v : m.neutral) expected += little_endian_hex(v);
  for (double v : m.pca_basis.row(4)) expected += little_endian_hex(v);
  for (double v : m.gmm_covariances[2].row(1)) expected += little_endian_hex(v);
  EXPECT_EQ(out, expected + "Nose \"tip\" 2\n");
}

TEST(VisualModel, WritesOneMatrixRowPerLine) {
  const std::string text = format_visual_model(small_model());
  EXPECT_THAT(text, HasSubstr("  \"frame_rate\": 100.0,\n"));
  EXPECT_THAT(text, HasSubstr("  \"min_segment_seconds\": 0.05,\n"));
  EXPECT_THAT(text, HasSubstr("\"neutral\": [0.3333333333333333, -0.0, 5e-324, 1e+300, -2.5, 12.0, "
                              "0.1, 1152921504606846976.0, -7e-05],\n"));
  EXPECT_THAT(text, HasSubstr("\"windows\": [[1.0], [-0.5, 0.0, 0.5], [1.0, -2.0, 1.0]]"));
  EXPECT_THAT(text, HasSubstr("\"static\": 2}"));
  // Braces 2, scalars and vectors 7 + 2 (pca) + 2 (gmm) + 2 (observation), object openings
  // and closings 4 x 2, matrices with their brackets: basis 11, rotation 5, means 5,
  // covariances 2 + 3 x 4.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2 + 13 + 8 + 11 + 5 + 5 + 14);
}

TEST(VisualModel, ReadsAndWritesFilesAtomically) {
  const ScratchDir dir("visual_model_files");
  write_visual_model(dir / "model.json", small_model());
  expect_same(read_visual_model(dir / "model.json"), small_model());
  // An invalid model is refused before anything reaches the disk.
  VisualModel bad = small_model();
  bad.gmm_weights(0) = 0.3;
  EXPECT_THAT([&] { write_visual_model(dir / "bad.json", bad); },
              ::testing::ThrowsMessage<Error>(HasSubstr("bad.json: /gmm/weights: must sum to 1")));
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.json"));
  EXPECT_EQ(dir.entries(), 1u);
}

std::string error_of(const std::string& text) {
  try {
    parse_visual_model(text, "m.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// The formatted small model, edited at a JSON pointer (a null value removes the field).
std::string edited(const std::string& pointer, const json& value) {
  json j = json::parse(format_visual_model(small_model()));
  const json::json_pointer p(pointer);
  json& parent = j[p.parent_pointer()];
  if (value.is_null() && parent.is_array()) {
    parent.erase(std::stoul(p.back()));
  } else if (value.is_null()) {
    parent.erase(p.back());
  } else {
    j[p] = value;
  }
  return j.dump();
}

TEST(VisualModel, ErrorsNameTheField) {
  const json ten = json::array({1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  const json rotation_z = json::array({{0, -1, 0}, {1, 0, 0}, {0, 0, 1}});
  const json reflection = json::array({{1, 0, 0}, {0, 1, 0}, {0, 0, -1}});
  const json eigen_up = json::array({4.5, 2.25, 1, 2, 0, 0, 0, 0, 0});
  for (const auto& [pointer, value, message] :
       std::vector<std::tuple<std::string, json, std::string>>{
           {"/format", "other", "/format: must be \"lasyn-visual-model\""},
           {"/version", 2, "/version: unsupported version (this lasyn reads version 1)"},
           {"/frame_rate", nullptr, "/frame_rate: is missing"},
           {"/frame_rate", 0, "/frame_rate: must be positive"},
           {"/frame_rate", "100", "/frame_rate: must be a finite number"},
           {"/units", "inch", "/units: must be cm, mm or m"},
           {"/units", "", "/units: must be a non-empty string"},
           {"/min_segment_seconds", -0.1, "/min_segment_seconds: must not be negative"},
           {"/markers/2", "Chin", "/markers/2: repeats \"Chin\""},
           {"/markers", json::array(), "/markers: must not be empty"},
           {"/markers", "Chin", "/markers: must be an array"},
           {"/extra", 1, "/extra: is not a field of a visual model"},
           {"/pca/means", 1, "/pca/means: is not a field of a visual model"},
           {"/neutral", ten, "/neutral: has 10 elements, expected 9 (3 per marker)"},
           {"/pca/mean", json::array({1}),
            "/pca/mean: has 1 elements, expected 9 (one per marker coordinate)"},
           {"/pca/basis/3/1", "x", "/pca/basis/3/1: must be a finite number"},
           {"/pca/basis/3/1", true, "/pca/basis/3/1: must be a finite number"},
           {"/pca/basis/4", json::array({1, 2, 3}),
            "/pca/basis/4: has 3 elements, expected 2 (as the first row)"},
           {"/pca/basis",
            json::array({json::array(), json::array(), json::array(), json::array(), json::array(),
                         json::array(), json::array(), json::array(), json::array()}),
            "/pca/basis: must have between 1 and 9 columns, not 0"},
           {"/pca/basis", json::array({ten, ten, ten, ten, ten, ten, ten, ten, ten}),
            "/pca/basis: must have between 1 and 9 columns, not 10"},
           {"/pca/eigenvalues", eigen_up,
            "/pca/eigenvalues/3: eigenvalues must not increase (1.0 then 2.0)"},
           {"/pca/eigenvalues/8", -1e-6, "/pca/eigenvalues/8: eigenvalue -1e-06 is negative"},
           {"/pca", json::array(), "/pca: must be an object"},
           {"/head/reference_rotation/0/0", 1.001, "/head/reference_rotation: is not orthonormal"},
           {"/head/reference_rotation", reflection,
            "/head/reference_rotation: has determinant -1.0, not +1: a reflection"},
           {"/head/reference_rotation/2", nullptr,
            "/head/reference_rotation: has 2 elements, expected 3 (a 3 x 3 rotation)"},
           {"/gmm/classes/2", "B", "/gmm/classes/2: repeats \"B\""},
           {"/gmm/classes/1", 7, "/gmm/classes/1: must be a non-empty string"},
           {"/gmm/weights", json::array({0.5, 0.5}),
            "/gmm/weights: has 2 elements, expected 3 (one per class)"},
           {"/gmm/weights", json::array({0, 0.7, 0.3}), "/gmm/weights/0: must be in (0, 1]"},
           {"/gmm/weights", json::array({1.5, -0.7, 0.2}), "/gmm/weights/0: must be in (0, 1]"},
           {"/gmm/weights/0", 0.3, "/gmm/weights: must sum to 1, not 1.1"},
           {"/gmm/means/1", json::array({1, 2, 3}),
            "/gmm/means/1: has 3 elements, expected 2 (as the first row)"},
           {"/gmm/means/0", json::array({1, 2, 3}),
            "/gmm/means/0: has 3 elements, expected 2 (one per PCA component)"},
           {"/gmm/covariances/1/0/1", 0.5,
            "/gmm/covariances/1: is not symmetric (entries 1,0 and 0,1 differ)"},
           {"/gmm/covariances/2", json::array({{1, 2}, {2, 1}}),
            "/gmm/covariances/2: is not positive definite"},
           {"/gmm/covariances/2", json::array({{1, 0}, {0, 0}}),
            "/gmm/covariances/2: is not positive definite"},
           {"/gmm/covariances/2", json::array({{1}}),
            "/gmm/covariances/2: has 1 elements, expected 2 (k x k for k PCA components)"},
           {"/gmm/covariances/0", nullptr,
            "/gmm/covariances: has 2 elements, expected 3 (one per class)"},
           {"/observation/streams/0/static", 3, "/observation/streams/0/static: must be 2"},
           {"/observation/streams/1/name", "face", "/observation/streams/1/name: must be \"head\""},
           {"/observation/streams/1/order", 1,
            "/observation/streams/1/order: is not a field of a visual model"},
           {"/observation/windows/1", json::array({-1, 0, 1}),
            "/observation/windows/1: is not HTS's window"},
           {"/observation/windows/2", json::array({1, -2}),
            "/observation/windows/2: has 2 elements, expected 3 (HTS's window)"},
           {"/observation", nullptr, "/observation: is missing"},
       }) {
    EXPECT_THAT(error_of(edited(pointer, value)), HasSubstr("m.json: " + message))
        << pointer << " = " << value.dump();
  }
  const json rotated = json::parse(edited("/head/reference_rotation", rotation_z));
  EXPECT_EQ(parse_visual_model(rotated.dump(), "m.json").head_reference(1, 0), 1.0);
}

TEST(VisualModel, RejectsInvalidJson) {
  EXPECT_THAT(error_of(""), HasSubstr("m.json: byte 0: not valid JSON (parse error at line 1, "
                                      "column 1: syntax error while parsing value"));
  EXPECT_THAT(error_of("{\"format\": "), HasSubstr("m.json: byte 11: not valid JSON"));
  EXPECT_THAT(error_of("[1e400]"), HasSubstr("m.json: not valid JSON ("));
  EXPECT_EQ(error_of("[]"), "m.json: top level: must be an object");
}

TEST(VisualModel, AcceptsRoundingNoiseWithinTolerances) {
  VisualModel m = small_model();
  m.gmm_weights(0) += 1e-12;
  m.gmm_covariances[1](0, 1) *= 1 + 1e-12;
  m.head_reference(0, 0) += 1e-12;
  m.pca_eigenvalues(8) = -4.5e-10;  // 1e-10 of the largest
  expect_same(parse_visual_model(format_visual_model(m), "m.json"), m);
  m.pca_eigenvalues(8) = -4.6e-9;  // beyond 1e-9 of the largest
  EXPECT_THAT(error_of(format_visual_model(m)), HasSubstr("/pca/eigenvalues/8: eigenvalue"));
}

}  // namespace
}  // namespace lasyn
