// The eigenresidual: when every cycle of the residual is one known shape (a band-limited
// KLGLOTT88 glottal flow derivative) stretched to its period, under an F0 glide of 150-400 Hz
// with shimmer, the learned waveform is that shape under the Hann window; frames are unit-RMS
// two-period windows of 2 N samples; the fit is sign- and thread-count-invariant and skips GCIs
// whose neighbours disagree with F0. Then the file format: exact bytes, round trip, errors.
#include "synth/eigenresidual.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/rng.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::ScratchDir;

constexpr double kRate = 16000;
constexpr double kFramePeriod = 80;
constexpr std::size_t kN = 160;  // 100 Hz
constexpr int kHarmonics = 10;   // 4 kHz at 400 Hz: every cycle band-limited at 16 kHz

// The periodic glottal flow derivative, phase tau in cycles with the closure at tau = 0 (open
// phase the 60 % before it), from its first kHarmonics Fourier terms.
struct Shape {
  std::vector<double> cosine, sine;
  Shape() : cosine(kHarmonics + 1), sine(kHarmonics + 1) {
    constexpr int kPoints = 1 << 14;
    constexpr double kOpen = 0.6;
    for (int i = 0; i < kPoints; ++i) {
      const double tau = -kOpen + static_cast<double>(i) / kPoints;  // one cycle from opening
      const double x = (tau + kOpen) / kOpen;
      const double value = x <= 1 ? 2 * x - 3 * x * x : 0.0;
      for (int h = 1; h <= kHarmonics; ++h) {
        cosine[h] += 2.0 / kPoints * value * std::cos(2 * std::numbers::pi * h * tau);
        sine[h] += 2.0 / kPoints * value * std::sin(2 * std::numbers::pi * h * tau);
      }
    }
  }
  double operator()(double tau) const {
    double sum = 0;
    for (int h = 1; h <= kHarmonics; ++h) {
      sum += cosine[h] * std::cos(2 * std::numbers::pi * h * tau) +
             sine[h] * std::sin(2 * std::numbers::pi * h * tau);
    }
    return sum;
  }
};

struct Utterance {
  std::vector<double> residual, f0;
  std::vector<std::size_t> gcis;
  EigenresidualUtterance view() const { return {residual, gcis, f0, kFramePeriod}; }
};

// Cycles between consecutive GCIs (whole samples), the phase linear within each.
Utterance make_utterance(double f0_start, double f0_end, double seconds, std::uint64_t seed) {
  static const Shape shape;
  Rng rng(seed);
  Utterance u;
  const auto length = static_cast<std::size_t>(seconds * kRate);
  for (double t = 0.01; t < seconds - 0.01;) {
    u.gcis.push_back(static_cast<std::size_t>(std::lround(t * kRate)));
    t += 1 / (f0_start + (f0_end - f0_start) * t / seconds);
  }
  u.residual.assign(length, 0.0);
  for (std::size_t k = 0; k + 1 < u.gcis.size(); ++k) {
    const double amplitude = rng.uniform(0.5, 1.5);
    const auto period = static_cast<double>(u.gcis[k + 1] - u.gcis[k]);
    for (std::size_t n = u.gcis[k]; n < u.gcis[k + 1]; ++n) {
      u.residual[n] = amplitude * shape(static_cast<double>(n - u.gcis[k]) / period);
    }
  }
  for (double t = 0; t * kFramePeriod < length; ++t) {
    u.f0.push_back(f0_start + (f0_end - f0_start) * t * kFramePeriod / kRate / seconds);
  }
  return u;
}

std::vector<double> expected_waveform() {
  static const Shape shape;
  std::vector<double> w(2 * kN);
  double energy = 0;
  for (std::size_t j = 0; j < w.size(); ++j) {
    const double tau = (static_cast<double>(j) - kN) / kN;
    w[j] = (0.5 - 0.5 * std::cos(std::numbers::pi * j / kN)) * shape(tau);
    energy += w[j] * w[j];
  }
  for (double& v : w) v *= std::sqrt(w.size() / energy);
  return w;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += a[i] * b[i];
    aa += a[i] * a[i];
    bb += b[i] * b[i];
  }
  return ab / std::sqrt(aa * bb);
}

double rms(const std::vector<double>& x) {
  double sum = 0;
  for (double v : x) sum += v * v;
  return std::sqrt(sum / x.size());
}

TEST(Eigenresidual, RecoversTheCommonShape) {
  const std::vector<Utterance> corpus = {make_utterance(150, 400, 0.6, 1),
                                         make_utterance(380, 200, 0.5, 2)};
  std::vector<EigenresidualUtterance> views;
  for (const auto& u : corpus) views.push_back(u.view());
  const EigenresidualFit fit = learn_eigenresidual(views, kRate);
  const std::vector<double>& w = fit.eigenresidual.waveform;
  ASSERT_EQ(w.size(), 2 * kN);
  EXPECT_EQ(fit.eigenresidual.period(), kN);
  EXPECT_DOUBLE_EQ(fit.eigenresidual.normalised_f0, 100);
  EXPECT_DOUBLE_EQ(fit.eigenresidual.sample_rate, kRate);
  EXPECT_NEAR(rms(w), 1, 1e-12);
  EXPECT_LT(w[kN], 0);
  const double r = correlation(w, expected_waveform());
  RecordProperty("correlation", std::to_string(r));
  RecordProperty("explained_variance", std::to_string(fit.explained_variance));
  EXPECT_GT(r, 0.999);
  EXPECT_GT(fit.explained_variance, 0.97);
  // Every GCI but each utterance's first and last has two consistent neighbours.
  EXPECT_EQ(fit.gcis, corpus[0].gcis.size() + corpus[1].gcis.size());
  EXPECT_EQ(fit.frames, fit.gcis - 4);
}

TEST(Eigenresidual, SignThreadsAndInconsistentNeighbours) {
  Utterance u = make_utterance(150, 400, 0.6, 3);
  const std::vector<EigenresidualUtterance> one = {u.view()};
  // N = 80 keeps the four fits fast.
  EigenresidualOptions serial{.normalised_f0 = 200, .threads = 1};
  const EigenresidualFit base = learn_eigenresidual(one, kRate, serial);

  Utterance inverted = u;
  for (double& v : inverted.residual) v = -v;
  const std::vector<EigenresidualUtterance> mixed = {u.view(), inverted.view(), u.view()};
  EigenresidualOptions two{.normalised_f0 = 200, .threads = 2};
  const EigenresidualFit a = learn_eigenresidual(mixed, kRate, serial);
  EXPECT_EQ(a.eigenresidual.waveform,
            learn_eigenresidual(mixed, kRate, two).eigenresidual.waveform);
  ASSERT_EQ(a.eigenresidual.waveform.size(), 160u);
  ASSERT_EQ(base.eigenresidual.waveform.size(), 160u);
  for (std::size_t j = 0; j < 160; ++j) {
    ASSERT_NEAR(a.eigenresidual.waveform[j], base.eigenresidual.waveform[j], 1e-9) << j;
  }

  // A spurious GCI halfway through a cycle: it and both its neighbours lose their frames.
  const std::size_t k = u.gcis.size() / 2;
  u.gcis.insert(u.gcis.begin() + k + 1, (u.gcis[k] + u.gcis[k + 1]) / 2);
  const std::vector<EigenresidualUtterance> spurious = {u.view()};
  EXPECT_EQ(learn_eigenresidual(spurious, kRate, serial).frames, base.frames - 2);
}

TEST(Eigenresidual, FrameOfACosine) {
  // A cosine of period T peaking at the GCI becomes Hann(j) cos(2 pi (j - N) / N) at any T, with
  // upsampling (T < N) or low-passed downsampling (T > N): two cycles over the 2 N samples.
  for (double period : {57.3, 160.0, 231.7}) {
    std::vector<double> residual(2000);
    for (std::size_t n = 0; n < residual.size(); ++n) {
      residual[n] = 3 * std::cos(2 * std::numbers::pi * (static_cast<double>(n) - 1000) / period);
    }
    const std::vector<double> frame = normalised_residual_frame(residual, 1000, period, kN);
    ASSERT_EQ(frame.size(), 2 * kN);
    EXPECT_NEAR(rms(frame), 1, 1e-12);
    std::vector<double> expected(2 * kN);
    for (std::size_t j = 0; j < expected.size(); ++j) {
      expected[j] = (0.5 - 0.5 * std::cos(std::numbers::pi * j / kN)) *
                    std::cos(2 * std::numbers::pi * (static_cast<double>(j) - kN) / kN);
    }
    const double scale = 1 / rms(expected);
    for (std::size_t j = 0; j < expected.size(); ++j) {
      ASSERT_NEAR(frame[j], scale * expected[j], 2e-3) << "period " << period << ", j " << j;
    }
  }
  EXPECT_EQ(normalised_residual_frame(std::vector<double>(500, 0.0), 250, 80, kN),
            std::vector<double>(2 * kN, 0.0));
}

TEST(Eigenresidual, RejectsBadInput) {
  Utterance u = make_utterance(150, 400, 0.3, 4);
  auto learn = [&](double rate, const EigenresidualOptions& options = {}) {
    const std::vector<EigenresidualUtterance> views = {u.view()};
    return learn_eigenresidual(views, rate, options);
  };
  EXPECT_THROW(learn(500), Error);
  EigenresidualOptions options;
  options.normalised_f0 = 5;  // N = 3200
  EXPECT_THROW(learn(kRate, options), Error);
  options = {};
  options.period_tolerance = 1;
  EXPECT_THROW(learn(kRate, options), Error);
  u.f0[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(learn(kRate), Error);
  u.f0[3] = 200;
  std::swap(u.gcis[4], u.gcis[5]);
  EXPECT_THROW(learn(kRate), Error);
  std::swap(u.gcis[4], u.gcis[5]);
  u.residual[7] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(learn(kRate), Error);
  u.residual[7] = 0;
  std::fill(u.f0.begin(), u.f0.end(), 0.0);
  try {
    learn(kRate);
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_STREQ(error.what(), "eigenresidual: no GCI has neighbours consistent with the F0 track");
  }
  EXPECT_THROW(learn_eigenresidual({}, kRate), Error);
}

TEST(EigenresidualFile, ExactTextAndRoundTrip) {
  const Eigenresidual small{{0, -0.5, 1.0 / 3, 1e-5, -3.5, 0.125, 2, 0}, 16000, 4000};
  EXPECT_EQ(format_eigenresidual(small),
            "lasyn-eigenresidual 16000 4000 8\n0\n-0.5\n0.333333333\n1e-05\n-3.5\n0.125\n2\n0\n");

  const std::vector<Utterance> corpus = {make_utterance(150, 400, 0.3, 5)};
  const std::vector<EigenresidualUtterance> views = {corpus[0].view()};
  const Eigenresidual learned =
      learn_eigenresidual(views, 22050, {.normalised_f0 = 200}).eigenresidual;
  const ScratchDir dir("eigenresidual");
  const std::filesystem::path path = dir / "eigenresidual.txt";
  write_eigenresidual(path, learned);
  const std::string bytes = read_file(path);
  const Eigenresidual back = read_eigenresidual(path);
  EXPECT_EQ(back.sample_rate, 22050);
  EXPECT_EQ(back.normalised_f0, learned.normalised_f0);  // 22050 / 110, written exactly
  ASSERT_EQ(back.waveform.size(), 220u);
  for (std::size_t j = 0; j < back.waveform.size(); ++j) {
    ASSERT_NEAR(back.waveform[j], learned.waveform[j], 5e-9 * std::abs(learned.waveform[j]));
  }
  EXPECT_EQ(format_eigenresidual(back), bytes);
}

void expect_parse_error(const std::string& text, const std::string& message) {
  try {
    parse_eigenresidual(text, "voice/eigenresidual.txt");
    FAIL() << "accepted: " << text;
  } catch (const Error& error) {
    EXPECT_EQ(error.what(), message);
  }
}

TEST(EigenresidualFile, ParseErrorsNameFileAndLine) {
  const std::string header = "lasyn-eigenresidual 16000 4000 8\n";
  expect_parse_error("",
                     "voice/eigenresidual.txt:1: empty file, expected the header "
                     "'lasyn-eigenresidual SAMPLE_RATE NORMALISED_F0 LENGTH'");
  expect_parse_error("lasyn-eigenresidue 16000 4000 8\n",
                     "voice/eigenresidual.txt:1: expected the header 'lasyn-eigenresidual "
                     "SAMPLE_RATE NORMALISED_F0 LENGTH', found 'lasyn-eigenresidue'");
  expect_parse_error(header + "0\n1\n2\n",
                     "voice/eigenresidual.txt:4: file ends after 3 of 8 values (truncated?)");
  expect_parse_error(header + "0\n1\nnan\n",
                     "voice/eigenresidual.txt:4: 'nan' is not a finite number");
  expect_parse_error(header + "0\n1\n1e999\n",
                     "voice/eigenresidual.txt:4: '1e999' is not a finite number");
  expect_parse_error(header + "0\n1 2\n",
                     "voice/eigenresidual.txt:3: more than one value on the line");
  expect_parse_error(header + "0\n\n", "voice/eigenresidual.txt:3: empty line, expected one value");
  expect_parse_error(header + "1\n2\n3\n4\n5\n6\n7\n8\n9\n",
                     "voice/eigenresidual.txt:10: more than the 8 values the header announces");
  expect_parse_error("lasyn-eigenresidual 16000 4000 10\n",
                     "voice/eigenresidual.txt:1: length 10 is not two periods of 4 samples "
                     "(sample rate / normalised F0)");
  expect_parse_error("lasyn-eigenresidual 16000 inf 8\n",
                     "voice/eigenresidual.txt:1: normalised F0 'inf' is not a finite number");
  expect_parse_error("lasyn-eigenresidual -16000 4000 8\n",
                     "voice/eigenresidual.txt:1: sample rate -16000 is not a positive number");
  expect_parse_error("lasyn-eigenresidual 16000 4000\n",
                     "voice/eigenresidual.txt:1: header: expected the header "
                     "'lasyn-eigenresidual SAMPLE_RATE NORMALISED_F0 LENGTH'");
  // CRLF line ends are read as LF.
  EXPECT_EQ(parse_eigenresidual("lasyn-eigenresidual 16000 4000 8\r\n1\r\n2\r\n3\r\n4\r\n5\r\n6\r\n"
                                "7\r\n8\r\n",
                                "crlf.txt")
                .waveform,
            std::vector<double>({1, 2, 3, 4, 5, 6, 7, 8}));
  // Writing what cannot be read back is refused.
  EXPECT_THROW(format_eigenresidual({{0, 1, 2}, 16000, 4000}), Error);
  EXPECT_THROW(format_eigenresidual(
                   {{0, 1, std::numeric_limits<double>::quiet_NaN(), 3, 4, 5, 6, 7}, 16000, 4000}),
               Error);
}

}  // namespace
}  // namespace lasyn
