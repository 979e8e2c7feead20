// append_dynamic_features against SPTK 3's `delta` with HTS's windows, on random float data of
// several lengths and widths (float32 in and out, as SPTK reads and writes).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "core/files.hpp"
#include "core/rng.hpp"
#include "synth/dynamic_features.hpp"
#include "tests/support/command.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::CommandResult;
using testing_support::missing_programs;
using testing_support::oracle_missing;
using testing_support::run_command;

using testing_support::ScratchDir;

// SPTK's output for `statics` (T x d, rounded to float), T x 3d.
Eigen::MatrixXd sptk_delta(const Eigen::MatrixXf& statics, const ScratchDir& dir) {
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = statics;
  std::string bytes(static_cast<std::size_t>(rows.size()) * sizeof(float), '\0');
  std::memcpy(bytes.data(), rows.data(), bytes.size());
  write_file(dir / "statics.f", bytes);
  const std::string command = "/usr/libexec/sptk/bin/delta -m " +
                              std::to_string(statics.cols() - 1) + " -d -0.5 0 0.5 -d 1 -2 1 " +
                              (dir / "statics.f").string();
  const CommandResult r = run_command(command);
  EXPECT_EQ(r.exit_code, 0) << command << ": " << r.err;
  const Eigen::Index width = 3 * statics.cols();
  EXPECT_EQ(r.out.size(), static_cast<std::size_t>(statics.rows() * width) * sizeof(float));
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> out(statics.rows(), width);
  std::memcpy(out.data(), r.out.data(), std::min(r.out.size(), out.size() * sizeof(float)));
  return out.cast<double>();
}

TEST(DynamicFeaturesSptk, MatchesSptkDelta) {
  if (oracle_missing(missing_programs({"/usr/libexec/sptk/bin/delta"}))) return;
  const ScratchDir dir("dynamic_features_sptk");
  Rng rng(2024);
  for (const auto& [frames, d] :
       std::vector<std::pair<int, int>>{{1, 1}, {2, 3}, {7, 1}, {500, 4}, {300, 12}}) {
    Eigen::MatrixXf statics(frames, d);
    for (Eigen::Index i = 0; i < statics.size(); ++i) {
      statics(i) = static_cast<float>(rng.normal(0, 5));
    }
    const Eigen::MatrixXd ours = append_dynamic_features(statics.cast<double>());
    const Eigen::MatrixXd theirs = sptk_delta(statics, dir);
    ASSERT_EQ(ours.rows(), theirs.rows());
    ASSERT_EQ(ours.cols(), theirs.cols());
    // SPTK computes in double and rounds to float: half an ulp of values up to ~80.
    EXPECT_LT((ours - theirs).cwiseAbs().maxCoeff(), 1e-5) << frames << " x " << d;
  }
}

}  // namespace
}  // namespace lasyn
