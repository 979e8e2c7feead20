// MLPG: the banded solver against dense normal equations built here from an explicit W, the
// boundary rules of HTS_PStreamSet_create, MSD voiced runs, and GV against a dense vector-form
// re-derivation of hts_engine's update.
#include "synth/mlpg.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

struct Stream {
  Eigen::MatrixXd means;
  Eigen::MatrixXd variances;
};

Stream random_stream(int frames, int dims, std::uint64_t seed) {
  Rng rng(seed);
  const int columns = dims * static_cast<int>(hts_windows().size());
  Stream s{Eigen::MatrixXd(frames, columns), Eigen::MatrixXd(frames, columns)};
  for (Eigen::Index i = 0; i < s.means.size(); ++i) {
    s.means(i) = rng.normal(0.0, 2.0);
    s.variances(i) = rng.uniform(0.1, 3.0);
  }
  return s;
}

// Rows of W for window i at frame tau, coefficients outside [0, T) simply absent.
Eigen::MatrixXd dense_window_matrix(int frames, const std::vector<DeltaWindow>& windows) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(frames * windows.size(), frames);
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const int left = windows[i].left();
    for (int tau = 0; tau < frames; ++tau) {
      for (int j = -left; j <= left; ++j) {
        if (tau + j >= 0 && tau + j < frames) {
          w(i * frames + tau, tau + j) = windows[i].coefficients[j + left];
        }
      }
    }
  }
  return w;
}

struct Dense {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
};

Dense dense_system(const Eigen::MatrixXd& means, const Eigen::MatrixXd& precisions, int dim,
                   int dims) {
  const int frames = static_cast<int>(means.rows());
  const std::vector<DeltaWindow>& windows = hts_windows();
  const Eigen::MatrixXd w = dense_window_matrix(frames, windows);
  Eigen::VectorXd p(w.rows()), mu(w.rows());
  for (std::size_t i = 0; i < windows.size(); ++i) {
    for (int t = 0; t < frames; ++t) {
      p[i * frames + t] = precisions(t, i * dims + dim);
      mu[i * frames + t] = means(t, i * dims + dim);
    }
  }
  return {w.transpose() * p.asDiagonal() * w, w.transpose() * p.asDiagonal() * mu};
}

Eigen::MatrixXd dense_solve(const Eigen::MatrixXd& means, const Eigen::MatrixXd& precisions,
                            int dims) {
  Eigen::MatrixXd c(means.rows(), dims);
  for (int m = 0; m < dims; ++m) {
    const Dense d = dense_system(means, precisions, m, dims);
    c.col(m) = d.a.colPivHouseholderQr().solve(d.b);
  }
  return c;
}

TEST(Mlpg, InverseVarianceFollowsHtsFinv) {
  EXPECT_EQ(hts_inverse_variance(4.0), 0.25);
  EXPECT_EQ(hts_inverse_variance(1e19), 0.0);
  EXPECT_EQ(hts_inverse_variance(-2e20), 0.0);
  EXPECT_EQ(hts_inverse_variance(1e-20), 1e38);
  EXPECT_EQ(hts_inverse_variance(0.0), 1e38);
  EXPECT_EQ(hts_inverse_variance(-1e-20), -1e38);
  EXPECT_EQ(hts_inverse_variance(-0.5), -2.0);
}

TEST(Mlpg, BandedSolverMatchesDenseNormalEquations) {
  const int frames = 200, dims = 3;
  const Stream s = random_stream(frames, dims, 11);
  const Eigen::MatrixXd precisions = s.variances.cwiseInverse();
  const Eigen::MatrixXd banded = solve_mlpg(s.means, precisions);
  const Eigen::MatrixXd dense = dense_solve(s.means, precisions, dims);
  ASSERT_EQ(banded.rows(), frames);
  ASSERT_EQ(banded.cols(), dims);
  EXPECT_LT((banded - dense).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(banded.cwiseAbs().maxCoeff(), 0.1);  // not a trivially zero answer
}

TEST(Mlpg, GenerateIgnoresDynamicsWhoseWindowsLeaveTheUtterance) {
  const int frames = 60, dims = 2;
  const Stream s = random_stream(frames, dims, 12);
  Eigen::MatrixXd precisions = s.variances.cwiseInverse();
  // HTS_PStreamSet_create: frames 0 and T-1 lose delta and delta-delta (half-width 1).
  for (int t : {0, frames - 1}) precisions.block(t, dims, 1, 2 * dims).setZero();
  EXPECT_EQ(boundary_precisions(s.variances, {}), precisions);
  const Eigen::MatrixXd generated = generate_parameters(s.means, s.variances);
  EXPECT_LT((generated - dense_solve(s.means, precisions, dims)).cwiseAbs().maxCoeff(), 1e-9);
  // And that differs from keeping the truncated boundary rows.
  EXPECT_GT((generated - solve_mlpg(s.means, s.variances.cwiseInverse())).cwiseAbs().maxCoeff(),
            1e-3);
}

TEST(Mlpg, ConstantMeansWithZeroDynamicsGiveTheMeans) {
  const int frames = 50, dims = 4;
  Stream s = random_stream(frames, dims, 13);
  s.means.rightCols(2 * dims).setZero();
  for (int m = 0; m < dims; ++m) s.means.col(m).setConstant(1.5 * m - 2.0);
  const Eigen::MatrixXd c = generate_parameters(s.means, s.variances);
  for (int m = 0; m < dims; ++m) {
    EXPECT_LT((c.col(m).array() - (1.5 * m - 2.0)).abs().maxCoeff(), 1e-12);
  }
}

TEST(Mlpg, SingleFrame) {
  Eigen::MatrixXd means(1, 3), variances(1, 3);
  means << 2.0, 5.0, 7.0;
  variances << 0.5, 1.0, 2.0;
  // Both dynamic windows reach outside: only the static Gaussian counts.
  EXPECT_DOUBLE_EQ(generate_parameters(means, variances)(0, 0), 2.0);
  // The bare solver keeps the truncated rows: delta has no in-range coefficient, delta-delta
  // keeps -2, so c = (p0 m0 - 2 p2 m2) / (p0 + 4 p2).
  const Eigen::MatrixXd raw = solve_mlpg(means, variances.cwiseInverse());
  EXPECT_NEAR(raw(0, 0), (2.0 * 2.0 - 2.0 * 0.5 * 7.0) / (2.0 + 4.0 * 0.5), 1e-15);
}

TEST(Mlpg, MsdStreamGeneratesVoicedRunsIndependently) {
  const int frames = 40;
  const Stream s = random_stream(frames, 1, 14);
  std::vector<bool> voiced(frames, false);
  const std::vector<std::pair<int, int>> runs = {{0, 9}, {14, 24}, {27, 28}, {31, 31}, {33, 39}};
  for (const auto& [first, last] : runs) {
    for (int t = first; t <= last; ++t) voiced[t] = true;
  }
  const Eigen::MatrixXd c = generate_msd_parameters(s.means, s.variances, voiced);
  int row = 0;
  for (const auto& [first, last] : runs) {
    const int length = last - first + 1;
    const Eigen::MatrixXd alone = generate_parameters(s.means.middleRows(first, length),
                                                      s.variances.middleRows(first, length));
    EXPECT_LT((c.middleRows(row, length) - alone).cwiseAbs().maxCoeff(), 1e-12)
        << "run " << first << ".." << last;
    row += length;
  }
  EXPECT_EQ(row, c.rows());
  // An isolated voiced frame keeps only its static mean.
  EXPECT_DOUBLE_EQ(c(10 + 11 + 2, 0), s.means(31, 0));
}

TEST(Mlpg, MsdBoundaryPrecisionsAreZeroNextToUnvoicedFrames) {
  const Stream s = random_stream(8, 1, 15);
  const std::vector<bool> voiced = {false, true, true, true, false, true, true, true};
  const Eigen::MatrixXd p = boundary_precisions(s.variances, voiced);
  for (int t = 0; t < 8; ++t) {
    EXPECT_EQ(p(t, 0), 1.0 / s.variances(t, 0));
    const bool interior = t == 2 || t == 6;
    EXPECT_EQ(p(t, 1) != 0.0, interior) << t;
    EXPECT_EQ(p(t, 2) != 0.0, interior) << t;
  }
  // The voiced frames concatenated, solved densely with those precisions.
  Eigen::MatrixXd means(6, 3), precisions(6, 3);
  int r = 0;
  for (int t = 0; t < 8; ++t) {
    if (!voiced[t]) continue;
    means.row(r) = s.means.row(t);
    precisions.row(r++) = p.row(t);
  }
  const Eigen::MatrixXd c = generate_msd_parameters(s.means, s.variances, voiced);
  EXPECT_LT((c - dense_solve(means, precisions, 1)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Mlpg, RejectsBadShapesAndSingularSystems) {
  const Stream s = random_stream(10, 2, 16);
  EXPECT_THROW(generate_parameters(s.means, s.variances.leftCols(3)), Error);
  EXPECT_THROW(generate_msd_parameters(s.means, s.variances, std::vector<bool>(9, true)), Error);
  Eigen::MatrixXd variances = s.variances;
  variances.col(0).setConstant(1e30);  // static ignored everywhere: nothing pins the level
  EXPECT_THROW(generate_parameters(s.means, variances), Error);
}

// hts_engine's GV update written with dense matrices: A c instead of band products.
Eigen::VectorXd dense_gv(const Dense& d, Eigen::VectorXd c, double target, double vari,
                         const std::vector<bool>& on) {
  const double frames = static_cast<double>(c.size());
  Eigen::ArrayXd s(c.size());
  for (Eigen::Index t = 0; t < c.size(); ++t) s[t] = on[t] ? 1.0 : 0.0;
  const double count = s.sum();
  const auto moments = [&](const Eigen::VectorXd& x) {
    const double mean = (x.array() * s).sum() / count;
    const double var = ((x.array() - mean).square() * s).sum() / count;
    return std::pair{mean, var};
  };
  auto [mean0, var0] = moments(c);
  c = (s * (std::sqrt(target / var0) * (c.array() - mean0) + mean0) + (1 - s) * c.array()).matrix();
  const double w = 1.0 / (3.0 * frames);
  double step = 0.1, previous = 0.0;
  for (int it = 1; it <= 5; ++it) {
    const auto [mean, var] = moments(c);
    const Eigen::VectorXd ac = d.a * c;
    const double objective = -(w * c.dot(d.b - 0.5 * ac) - 0.5 * var * vari * (var - 2 * target));
    const Eigen::ArrayXd dev = c.array() - mean;
    const Eigen::ArrayXd h = -w * d.a.diagonal().array() -
                             2.0 / (frames * frames) *
                                 ((frames - 1) * vari * (var - target) + 2.0 * vari * dev.square());
    const double dv = -2.0 * vari * (var - target) / frames;
    const Eigen::ArrayXd direction = (w * (d.b - ac).array() + s * dv * dev) / h;
    if (it > 1 && objective > previous) step *= 0.5;
    if (it > 1 && objective < previous) step *= 1.2;
    c = (c.array() + s * step * direction).matrix();
    previous = objective;
  }
  return c;
}

// The variance of x over the frames where `enabled` holds, as GV measures a trajectory.
double gv_frames_variance(const Eigen::VectorXd& x, const std::vector<bool>& enabled) {
  double sum = 0, squares = 0, n = 0;
  for (Eigen::Index t = 0; t < x.size(); ++t) {
    if (!enabled[static_cast<std::size_t>(t)]) continue;
    sum += x[t], squares += x[t] * x[t], n += 1;
  }
  return squares / n - (sum / n) * (sum / n);
}

TEST(Mlpg, GlobalVarianceMatchesDenseUpdateAndBringsTheVarianceToItsTarget) {
  const int frames = 120, dims = 2;
  const Stream s = random_stream(frames, dims, 17);
  GlobalVariance gv{Eigen::Vector2d(3.0, 0.8), Eigen::Vector2d(2.0, 5.0), 1.5, {}};
  gv.enabled.assign(frames, true);
  for (int t = 50; t < 70; ++t) gv.enabled[t] = false;
  const Eigen::MatrixXd plain = generate_parameters(s.means, s.variances);
  const Eigen::MatrixXd with_gv = generate_parameters(s.means, s.variances, hts_windows(), gv);
  const Eigen::MatrixXd precisions = boundary_precisions(s.variances, {});
  for (int m = 0; m < dims; ++m) {
    const Eigen::VectorXd expected =
        dense_gv(dense_system(s.means, precisions, m, dims), plain.col(m), gv.mean[m] * gv.weight,
                 gv.vari[m], gv.enabled);
    EXPECT_LT((with_gv.col(m) - expected).cwiseAbs().maxCoeff(), 1e-9) << m;
    for (int t = 50; t < 70; ++t) EXPECT_EQ(with_gv(t, m), plain(t, m));
  }
  // What GV is for: over the frames it governs, each dimension's variance comes closer to its
  // target (mean x weight) than MLPG alone leaves it, whichever side it starts from. Measured
  // (plain -> GV, target): 2.11 -> 4.82, 4.5; 1.30 -> 1.186, 1.2.
  for (int m = 0; m < dims; ++m) {
    const double target = gv.mean[m] * gv.weight;
    EXPECT_LT(std::abs(gv_frames_variance(with_gv.col(m), gv.enabled) - target),
              std::abs(gv_frames_variance(plain.col(m), gv.enabled) - target))
        << m;
  }
  // All frames switched off: GV leaves MLPG alone.
  gv.enabled.assign(frames, false);
  EXPECT_EQ(generate_parameters(s.means, s.variances, hts_windows(), gv), plain);
}

}  // namespace
}  // namespace lasyn
