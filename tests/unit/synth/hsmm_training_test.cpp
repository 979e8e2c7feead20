// The training recipe on data drawn from known HSMMs: three units, a plain two-value stream whose
// means depend on the unit, the state and (for unit A) the next unit, and an MSD stream absent in
// unit B. The trainer must find the right structure and values, never lower the likelihood in
// an EM stage, and give the same voice on any thread count.

#include "synth/hsmm_training.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

constexpr int kStates = 5;
const std::vector<std::string> kUnits = {"A", "B", "C"};

double true_mean(int unit, int state, int next_unit) {
  return unit * 10.0 + state * 1.5 + (unit == 0 && next_unit == 2 ? 0.6 : 0.0);
}

// Statics only: the data jump from state to state, as no smooth trajectory would, and deltas
// of such jumps would describe the data generator rather than the trainer.
ObservationLayout layout() { return {{{"SPEC", 2, false}, {"LF0", 1, true}}, 1}; }

TrainingData make_data(int utterances, std::uint64_t seed) {
  Rng rng(seed);
  TrainingData data;
  data.layout = layout();
  for (int u = 0; u < utterances; ++u) {
    const int labels = rng.integer(4, 7);
    std::vector<int> sequence;
    for (int l = 0; l < labels; ++l) sequence.push_back(rng.integer(0, 2));
    std::vector<Eigen::RowVector2d> spec;
    std::vector<double> lf0;
    std::vector<bool> voiced;
    TrainingUtterance utt{"utt" + std::to_string(u), {}, {}};
    std::vector<std::string> units, contexts;
    for (int l = 0; l < labels; ++l) {
      const int unit = sequence[l];
      const int next = l + 1 < labels ? sequence[l + 1] : -1;
      utt.label_starts.push_back(static_cast<int>(spec.size()));
      units.push_back(kUnits[unit]);
      contexts.push_back((l > 0 ? kUnits[sequence[l - 1]] : "x") + "-" + kUnits[unit] + "+" +
                         (next >= 0 ? kUnits[next] : "x"));
      for (int k = 0; k < kStates; ++k) {
        const int d = std::max(1, static_cast<int>(std::lround(rng.normal(6, 1.4))));
        for (int f = 0; f < d; ++f) {
          const double m = true_mean(unit, k, next);
          spec.push_back({rng.normal(m, 0.3), rng.normal(-m, 0.3)});
          voiced.push_back(unit != 1);
          lf0.push_back(rng.normal(5 + 0.1 * k, 0.05));
        }
      }
    }
    Eigen::MatrixXd statics(static_cast<Eigen::Index>(spec.size()), 2);
    for (std::size_t t = 0; t < spec.size(); ++t) statics.row(t) = spec[t];
    utt.frames.resize(statics.rows(), 3);
    for (Eigen::Index t = 0; t < statics.rows(); ++t)
      utt.frames.row(t) << statics.row(t), voiced[t] ? lf0[t] : kUnvoicedValue;
    data.utterances.push_back(std::move(utt));
    data.units.push_back(units);
    data.contexts.push_back(contexts);
  }
  return data;
}

std::vector<HtsQuestion> questions() {
  std::vector<HtsQuestion> q;
  for (const std::string& u : kUnits) {
    q.push_back({"L-" + u, {u + "-*"}});
    q.push_back({"C-" + u, {"*-" + u + "+*"}});
    q.push_back({"R-" + u, {"*+" + u}});
  }
  return q;
}

TrainedVoice train(unsigned threads) {
  TrainingOptions options;
  options.estep.threads = threads;
  options.variance_floor = 1e-4;  // HTS's 0.01 of the global variance is above the noise here
  return train_voice(make_data(40, 7), questions(), options);
}

const TrainedVoice& voice() {
  static const TrainedVoice v = train(2);
  return v;
}

int ref_of(const TrainedVoice& v, std::size_t stream, int state, const std::string& context) {
  std::vector<bool> answers;
  for (const HtsQuestion& q : v.questions) answers.push_back(hts_question_match(q, context));
  const ContextTree& tree = v.trees[stream][state];
  const std::vector<int> leaves = tree.leaves();
  const int leaf = find_leaf(tree, answers);
  return static_cast<int>(std::find(leaves.begin(), leaves.end(), leaf) - leaves.begin());
}

// The global variance's mean by its definition (HTS's training step 6): per utterance, the
// variance of one static value over the frames where its stream is present (two at least);
// then the mean over the utterances.
double mean_utterance_variance(const TrainingData& data, Eigen::Index column) {
  double sum = 0;
  int utterances = 0;
  for (const TrainingUtterance& u : data.utterances) {
    std::vector<double> values;
    for (Eigen::Index t = 0; t < u.frames.rows(); ++t)
      if (u.frames(t, column) != kUnvoicedValue) values.push_back(u.frames(t, column));
    if (values.size() < 2) continue;
    double mean = 0, variance = 0;
    for (double v : values) mean += v / static_cast<double>(values.size());
    for (double v : values)
      variance += (v - mean) * (v - mean) / static_cast<double>(values.size());
    sum += variance;
    ++utterances;
  }
  return sum / utterances;
}

TEST(HsmmTraining, EmStagesNeverLowerTheLikelihood) {
  ASSERT_EQ(voice().stages.size(), 2u);
  for (const StageLog& stage : voice().stages) {
    ASSERT_EQ(stage.log_likelihood.size(), 6u) << stage.name;
    for (std::size_t i = 1; i < stage.log_likelihood.size(); ++i)
      EXPECT_GE(stage.log_likelihood[i], stage.log_likelihood[i - 1] - 1e-9)
          << stage.name << " " << i;
  }
  for (const UnitTrainingResult& unit : voice().units)
    for (std::size_t i = 1; i < unit.log_likelihood.size(); ++i)
      EXPECT_GE(unit.log_likelihood[i], unit.log_likelihood[i - 1] - 1e-9) << unit.unit;
  // Context-dependent models explain the next-unit effect that monophones cannot.
  EXPECT_GT(voice().stages[1].log_likelihood.back(),
            voice().stages[0].log_likelihood.back() + 0.05);
  EXPECT_TRUE(voice().failed.empty());
}

TEST(HsmmTraining, TreesFindTheContextEffectAndTheMeans) {
  for (int k = 0; k < kStates; ++k) {
    for (int unit = 0; unit < 3; ++unit) {
      for (int next = 0; next < 3; ++next) {
        const std::string context = "x-" + kUnits[unit] + "+" + kUnits[next];
        const StreamPdf& pdf = voice().models.pdfs[0][k][ref_of(voice(), 0, k, context)];
        EXPECT_NEAR(pdf.mean(0), true_mean(unit, k, next), 0.15) << context << " state " << k;
        EXPECT_NEAR(pdf.mean(1), -true_mean(unit, k, next), 0.15) << context << " state " << k;
        EXPECT_NEAR(std::sqrt(pdf.variance(0)), 0.3, 0.08) << context << " state " << k;
      }
    }
    // A before C differs from A before A; B's model does not care about its neighbour.
    EXPECT_NE(ref_of(voice(), 0, k, "x-A+C"), ref_of(voice(), 0, k, "x-A+A"));
    EXPECT_EQ(ref_of(voice(), 0, k, "x-B+C"), ref_of(voice(), 0, k, "x-B+A"));
  }
}

TEST(HsmmTraining, MsdWeightsAndDurations) {
  for (int k = 0; k < kStates; ++k) {
    EXPECT_GT(voice().models.pdfs[1][k][ref_of(voice(), 1, k, "x-A+B")].weight, 0.97);
    EXPECT_LT(voice().models.pdfs[1][k][ref_of(voice(), 1, k, "x-B+A")].weight, 0.03);
    EXPECT_NEAR(voice().models.pdfs[1][k][ref_of(voice(), 1, k, "x-C+C")].mean(0), 5 + 0.1 * k,
                0.03);
  }
  for (const DurationPdf& d : voice().models.durations)
    for (int k = 0; k < kStates; ++k) EXPECT_NEAR(d.mean(k), 6, 0.8) << k;
  // Global variance against its definition, computed here from the training data themselves.
  const TrainingData data = make_data(40, 7);
  for (const auto& [stream, column] : {std::pair{0, 0}, std::pair{0, 1}, std::pair{1, 2}}) {
    const Eigen::Index d = column == 2 ? 0 : column;
    const double expected = mean_utterance_variance(data, column);
    EXPECT_NEAR(voice().gv[stream].mean(d), expected, 1e-9 * expected) << "column " << column;
  }
}

TEST(HsmmTraining, SameVoiceOnOneThread) {
  const TrainedVoice one = train(1);
  ASSERT_EQ(one.models.pdfs.size(), voice().models.pdfs.size());
  for (std::size_t s = 0; s < one.models.pdfs.size(); ++s)
    for (int k = 0; k < kStates; ++k) {
      ASSERT_EQ(one.models.pdfs[s][k].size(), voice().models.pdfs[s][k].size());
      for (std::size_t i = 0; i < one.models.pdfs[s][k].size(); ++i) {
        EXPECT_EQ(one.models.pdfs[s][k][i].mean, voice().models.pdfs[s][k][i].mean);
        EXPECT_EQ(one.models.pdfs[s][k][i].variance, voice().models.pdfs[s][k][i].variance);
      }
    }
  EXPECT_EQ(one.stages[1].log_likelihood, voice().stages[1].log_likelihood);
}

TEST(HsmmTraining, RejectsInconsistentData) {
  TrainingData data = make_data(3, 1);
  data.contexts[1].pop_back();
  EXPECT_THROW(train_voice(data, questions(), {}), Error);
  data = make_data(3, 1);
  data.utterances[0].frames.conservativeResize(Eigen::NoChange, 2);
  EXPECT_THROW(train_voice(data, questions(), {}), Error);
}

}  // namespace
}  // namespace lasyn
