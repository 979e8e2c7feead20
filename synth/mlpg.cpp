#include "synth/mlpg.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace lasyn {
namespace {

const char* const kWhere = "mlpg";

// hts_engine's GV constants (HTS_hidden.h): iterations, initial step and its adaptation, and the
// weights of the HMM and GV terms of the objective.
constexpr int kGvIterations = 5;
constexpr double kStepInit = 0.1;
constexpr double kStepDecrease = 0.5;
constexpr double kStepIncrease = 1.2;
constexpr double kHmmWeight = 1.0;
constexpr double kGvWeight = 1.0;

int half_width(const std::vector<DeltaWindow>& windows) {
  if (windows.empty()) throw Error(kWhere, "no windows");
  int widest = 0;
  for (const DeltaWindow& window : windows) {
    if (window.coefficients.size() % 2 == 0) {
      throw Error(kWhere, fmt::format("a window has an even number of coefficients ({})",
                                      window.coefficients.size()));
    }
    widest = std::max(widest, window.left());
  }
  return widest;
}

// The number of static dimensions, after checking both matrices have T x (d * windows) shape.
int static_dims(const Eigen::MatrixXd& means, const Eigen::MatrixXd& other,
                const std::vector<DeltaWindow>& windows) {
  const Eigen::Index count = static_cast<Eigen::Index>(windows.size());
  if (means.rows() != other.rows() || means.cols() != other.cols() || means.cols() % count != 0) {
    throw Error(
        kWhere,
        fmt::format(
            "means are {} x {} and (inverse) variances {} x {}; both must be frames x (dims * {})",
            means.rows(), means.cols(), other.rows(), other.cols(), count));
  }
  return static_cast<int>(means.cols() / count);
}

// For one static dimension, the upper band of A = W' P W, band(t, k) = A(t, t + k), and
// b = W' P mu.
struct BandSystem {
  int frames = 0;
  int width = 0;
  std::vector<double> band;
  std::vector<double> rhs;
  double& at(int t, int k) { return band[static_cast<std::size_t>(t) * width + k]; }
  double at(int t, int k) const { return band[static_cast<std::size_t>(t) * width + k]; }
};

// Each feature row of W (frame tau, window i) adds its outer product p * a a' to A; its
// coefficients that fall outside [0, T) are dropped rather than clamped, as hts_engine does.
BandSystem normal_equations(const Eigen::MatrixXd& means, const Eigen::MatrixXd& precisions,
                            const std::vector<DeltaWindow>& windows, int dims, int dim) {
  BandSystem system;
  system.frames = static_cast<int>(means.rows());
  system.width = 2 * half_width(windows) + 1;
  system.band.assign(static_cast<std::size_t>(system.frames) * system.width, 0.0);
  system.rhs.assign(system.frames, 0.0);
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const std::vector<double>& a = windows[i].coefficients;
    const int left = windows[i].left();
    const Eigen::Index column = static_cast<Eigen::Index>(i) * dims + dim;
    for (int tau = 0; tau < system.frames; ++tau) {
      const double p = precisions(tau, column);
      if (p == 0.0) continue;
      const double pm = p * means(tau, column);
      for (int j = -left; j <= left; ++j) {
        const int t = tau + j;
        const double aj = a[j + left];
        if (aj == 0.0 || t < 0 || t >= system.frames) continue;
        system.rhs[t] += aj * pm;
        for (int l = j; l <= left && tau + l < system.frames; ++l) {
          if (a[l + left] != 0.0) system.at(t, l - j) += p * aj * a[l + left];
        }
      }
    }
  }
  return system;
}

// Banded LDL': afterwards at(t, 0) holds D(t) and at(t, k) holds L(t + k, t).
void factorize(BandSystem& s) {
  for (int t = 0; t < s.frames; ++t) {
    for (int i = 1; i < s.width && t >= i; ++i)
      s.at(t, 0) -= s.at(t - i, i) * s.at(t - i, i) * s.at(t - i, 0);
    if (!(s.at(t, 0) > 0.0)) {
      throw Error(kWhere,
                  fmt::format("singular system at frame {} (no usable precision there)", t));
    }
    for (int i = 1; i < s.width; ++i) {
      for (int j = 1; i + j < s.width && t >= j; ++j) {
        s.at(t, i) -= s.at(t - j, j) * s.at(t - j, i + j) * s.at(t - j, 0);
      }
      s.at(t, i) /= s.at(t, 0);
    }
  }
}

// Overwrites the system with its factors.
Eigen::VectorXd solve(BandSystem& s) {
  factorize(s);
  std::vector<double> g(s.frames);
  for (int t = 0; t < s.frames; ++t) {
    g[t] = s.rhs[t];
    for (int i = 1; i < s.width && t >= i; ++i) g[t] -= s.at(t - i, i) * g[t - i];
  }
  Eigen::VectorXd c(s.frames);
  for (int t = s.frames - 1; t >= 0; --t) {
    c[t] = g[t] / s.at(t, 0);
    for (int i = 1; i < s.width && t + i < s.frames; ++i) c[t] -= s.at(t, i) * c[t + i];
  }
  return c;
}

Eigen::VectorXd band_times(const BandSystem& s, const Eigen::VectorXd& c) {
  Eigen::VectorXd product(s.frames);
  for (int t = 0; t < s.frames; ++t) {
    double sum = s.at(t, 0) * c[t];
    for (int i = 1; i < s.width; ++i) {
      if (t + i < s.frames) sum += s.at(t, i) * c[t + i];
      if (t >= i) sum += s.at(t - i, i) * c[t - i];
    }
    product[t] = sum;
  }
  return product;
}

struct Moments {
  double mean = 0.0;
  double variance = 0.0;
};

Moments enabled_moments(const Eigen::VectorXd& c, const std::vector<bool>& enabled, int count) {
  Moments m;
  for (Eigen::Index t = 0; t < c.size(); ++t) {
    if (enabled[t]) m.mean += c[t];
  }
  m.mean /= count;
  for (Eigen::Index t = 0; t < c.size(); ++t) {
    if (enabled[t]) m.variance += (c[t] - m.mean) * (c[t] - m.mean);
  }
  m.variance /= count;
  return m;
}

struct GvTarget {
  double mean = 0.0;  // already scaled by the GV weight
  double vari = 0.0;
  const std::vector<bool>* enabled = nullptr;
  int count = 0;
  int windows = 0;
};

// HTS_PStream_calc_derivative: fills `step_direction` with the Newton-like update of each frame
// and returns the objective hts_engine compares between iterations.
double gv_derivative(const BandSystem& s, const GvTarget& gv, const Eigen::VectorXd& c,
                     Eigen::VectorXd& step_direction) {
  const double frames = s.frames;
  const double w = 1.0 / (gv.windows * frames);
  const Moments m = enabled_moments(c, *gv.enabled, gv.count);
  const double gv_objective =
      -0.5 * kGvWeight * m.variance * gv.vari * (m.variance - 2.0 * gv.mean);
  const double dv = -2.0 * gv.vari * (m.variance - gv.mean) / frames;
  const Eigen::VectorXd ac = band_times(s, c);
  double hmm_objective = 0.0;
  for (int t = 0; t < s.frames; ++t) {
    hmm_objective += kHmmWeight * w * c[t] * (s.rhs[t] - 0.5 * ac[t]);
    const double deviation = c[t] - m.mean;
    const double h =
        -kHmmWeight * w * s.at(t, 0) - kGvWeight * 2.0 / (frames * frames) *
                                           ((frames - 1) * gv.vari * (m.variance - gv.mean) +
                                            2.0 * gv.vari * deviation * deviation);
    double gradient = kHmmWeight * w * (s.rhs[t] - ac[t]);
    if ((*gv.enabled)[t]) gradient += kGvWeight * dv * deviation;
    step_direction[t] = gradient / h;
  }
  return -(hmm_objective + gv_objective);
}

// HTS_PStream_gv_parmgen: scale the enabled frames to the GV mean about their mean
// (HTS_PStream_conv_gv), then a few adaptive-step iterations. A flat trajectory cannot be
// scaled and is left as generated (hts_engine would divide by zero).
void apply_gv(const BandSystem& s, const GvTarget& gv, Eigen::VectorXd& c) {
  const std::vector<bool>& enabled = *gv.enabled;
  const Moments m = enabled_moments(c, enabled, gv.count);
  if (!(m.variance > 0.0)) return;
  const double ratio = std::sqrt(gv.mean / m.variance);
  for (int t = 0; t < s.frames; ++t) {
    if (enabled[t]) c[t] = ratio * (c[t] - m.mean) + m.mean;
  }
  double step = kStepInit;
  double previous = 0.0;
  Eigen::VectorXd direction(s.frames);
  for (int iteration = 1; iteration <= kGvIterations; ++iteration) {
    const double objective = gv_derivative(s, gv, c, direction);
    if (iteration > 1) {
      if (objective > previous) step *= kStepDecrease;
      if (objective < previous) step *= kStepIncrease;
    }
    for (int t = 0; t < s.frames; ++t) {
      if (enabled[t]) c[t] += step * direction[t];
    }
    previous = objective;
  }
}

Eigen::MatrixXd generate(const Eigen::MatrixXd& means, const Eigen::MatrixXd& precisions,
                         const std::vector<DeltaWindow>& windows,
                         const std::optional<GlobalVariance>& gv,
                         const std::vector<bool>& gv_enabled) {
  const int dims = static_dims(means, precisions, windows);
  Eigen::MatrixXd result(means.rows(), dims);
  if (means.rows() == 0) return result;
  if (gv && (gv->mean.size() != dims || gv->vari.size() != dims)) {
    throw Error(kWhere, fmt::format("GV has {} means and {} variances for {} dimensions",
                                    gv->mean.size(), gv->vari.size(), dims));
  }
  int gv_count = 0;
  for (bool on : gv_enabled) gv_count += on ? 1 : 0;
  // Dimensions are independent and each writes its own column: the same bytes on any threads.
  parallel_for(static_cast<std::size_t>(dims), [&](std::size_t dim) {
    const int m = static_cast<int>(dim);
    BandSystem system = normal_equations(means, precisions, windows, dims, m);
    if (!gv || gv_count == 0) {
      result.col(m) = solve(system);
      return;
    }
    const BandSystem unfactored = system;
    Eigen::VectorXd c = solve(system);
    const GvTarget target{gv->mean[m] * gv->weight, gv->vari[m], &gv_enabled, gv_count,
                          static_cast<int>(windows.size())};
    apply_gv(unfactored, target, c);
    result.col(m) = c;
  });
  return result;
}

std::vector<bool> gv_flags(const std::optional<GlobalVariance>& gv, Eigen::Index frames) {
  if (!gv || gv->enabled.empty()) return std::vector<bool>(frames, true);
  if (static_cast<Eigen::Index>(gv->enabled.size()) != frames) {
    throw Error(kWhere,
                fmt::format("GV switch has {} flags for {} frames", gv->enabled.size(), frames));
  }
  return gv->enabled;
}

}  // namespace

double hts_inverse_variance(double variance) {
  constexpr double kHuge = 1.0e+38, kLarge = 1.0e+19, kSmall = 1.0e-19;
  if (variance >= kLarge || variance <= -kLarge) return 0.0;
  if (variance <= kSmall && variance >= 0.0) return kHuge;
  if (variance >= -kSmall && variance < 0.0) return -kHuge;
  return 1.0 / variance;
}

Eigen::MatrixXd solve_mlpg(const Eigen::MatrixXd& means, const Eigen::MatrixXd& precisions,
                           const std::vector<DeltaWindow>& windows) {
  return generate(means, precisions, windows, std::nullopt, {});
}

Eigen::MatrixXd boundary_precisions(const Eigen::MatrixXd& variances,
                                    const std::vector<bool>& present,
                                    const std::vector<DeltaWindow>& windows) {
  const int dims = static_dims(variances, variances, windows);
  const int frames = static_cast<int>(variances.rows());
  if (!present.empty() && static_cast<int>(present.size()) != frames) {
    throw Error(kWhere, fmt::format("{} frame flags for {} frames", present.size(), frames));
  }
  const auto usable = [&](int t) {
    return t >= 0 && t < frames && (present.empty() || present[t]);
  };
  Eigen::MatrixXd precisions = variances.unaryExpr(&hts_inverse_variance);
  for (std::size_t k = 1; k < windows.size(); ++k) {
    const int left = windows[k].left();
    for (int t = 0; t < frames; ++t) {
      bool inside = true;
      for (int s = -left; s <= left && inside; ++s) inside = usable(t + s);
      if (!inside) precisions.block(t, static_cast<Eigen::Index>(k) * dims, 1, dims).setZero();
    }
  }
  return precisions;
}

Eigen::MatrixXd generate_parameters(const Eigen::MatrixXd& means, const Eigen::MatrixXd& variances,
                                    const std::vector<DeltaWindow>& windows,
                                    const std::optional<GlobalVariance>& gv) {
  static_dims(means, variances, windows);
  return generate(means, boundary_precisions(variances, {}, windows), windows, gv,
                  gv_flags(gv, means.rows()));
}

Eigen::MatrixXd generate_msd_parameters(const Eigen::MatrixXd& means,
                                        const Eigen::MatrixXd& variances,
                                        const std::vector<bool>& voiced,
                                        const std::vector<DeltaWindow>& windows,
                                        const std::optional<GlobalVariance>& gv) {
  static_dims(means, variances, windows);
  if (static_cast<Eigen::Index>(voiced.size()) != means.rows()) {
    throw Error(kWhere, fmt::format("{} voicing flags for {} frames", voiced.size(), means.rows()));
  }
  const Eigen::MatrixXd precisions = boundary_precisions(variances, voiced, windows);
  const std::vector<bool> all_enabled = gv_flags(gv, means.rows());
  std::vector<int> rows;
  std::vector<bool> enabled;
  for (int t = 0; t < static_cast<int>(voiced.size()); ++t) {
    if (!voiced[t]) continue;
    rows.push_back(t);
    enabled.push_back(all_enabled[t]);
  }
  Eigen::MatrixXd voiced_means(rows.size(), means.cols());
  Eigen::MatrixXd voiced_precisions(rows.size(), means.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    voiced_means.row(r) = means.row(rows[r]);
    voiced_precisions.row(r) = precisions.row(rows[r]);
  }
  return generate(voiced_means, voiced_precisions, windows, gv, enabled);
}

}  // namespace lasyn
