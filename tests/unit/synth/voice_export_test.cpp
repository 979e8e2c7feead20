// A trained voice as .htsvoice: hts_engine's tree walk (find_hts_pdf) on the exported voice must
// reach, for every context, the PDF the trainer's own trees give it, and the file must read
// back to the same voice.
#include "synth/voice_export.hpp"

#include <gtest/gtest.h>

#include "core/rng.hpp"

namespace lasyn {
namespace {

// A small voice trained on two-unit data whose means depend on both neighbours, so that the
// trees have several levels.
TrainedVoice small_voice() {
  Rng rng(5);
  TrainingData data;
  data.layout = {{{"A", 1, false}, {"B", 1, true}}, 1};
  const std::vector<std::string> units = {"p", "q", "r"};
  for (int u = 0; u < 30; ++u) {
    TrainingUtterance utt{"u" + std::to_string(u), {}, {}};
    std::vector<int> seq;
    for (int l = 0; l < 6; ++l) seq.push_back(rng.integer(0, 2));
    std::vector<double> a, b;
    data.units.emplace_back();
    data.contexts.emplace_back();
    for (int l = 0; l < 6; ++l) {
      const int left = l > 0 ? seq[l - 1] : 0, right = l < 5 ? seq[l + 1] : 0;
      utt.label_starts.push_back(static_cast<int>(a.size()));
      data.units.back().push_back(units[seq[l]]);
      data.contexts.back().push_back(units[left] + "-" + units[seq[l]] + "+" + units[right]);
      for (int k = 0; k < 5; ++k)
        for (int f = 0; f < 4; ++f) {
          a.push_back(rng.normal(seq[l] * 10 + k * 2 + left + 0.5 * right, 0.2));
          b.push_back(seq[l] == 1 ? kUnvoicedValue : rng.normal(3 + right, 0.1));
        }
    }
    utt.frames.resize(static_cast<Eigen::Index>(a.size()), 2);
    for (std::size_t t = 0; t < a.size(); ++t) utt.frames.row(t) << a[t], b[t];
    data.utterances.push_back(std::move(utt));
  }
  std::vector<HtsQuestion> questions;
  for (const std::string& u : units) {
    questions.push_back({"L-" + u, {u + "-*"}});
    questions.push_back({"C-" + u, {"*-" + u + "+*"}});
    questions.push_back({"R-" + u, {"*+" + u}});
  }
  TrainingOptions options;
  options.variance_floor = 1e-4;
  options.monophone_iterations = options.clustered_iterations = 2;
  return train_voice(data, questions, options);
}

int leaf_rank(const ContextTree& tree, const std::vector<HtsQuestion>& questions,
              const std::string& context) {
  std::vector<bool> answers;
  for (const HtsQuestion& q : questions) answers.push_back(hts_question_match(q, context));
  const std::vector<int> leaves = tree.leaves();
  return static_cast<int>(std::find(leaves.begin(), leaves.end(), find_leaf(tree, answers)) -
                          leaves.begin());
}

TEST(VoiceExport, HtsTreeWalksReachTheTrainersLeaves) {
  const TrainedVoice trained = small_voice();
  const HtsVoice voice = export_voice(trained, {});
  ASSERT_EQ(voice.streams.size(), 2u);
  std::size_t deepest = 0;
  const std::vector<std::string> units = {"p", "q", "r"};
  for (const std::string& l : units)
    for (const std::string& c : units)
      for (const std::string& r : units) {
        const std::string context = l + "-" + c + "+" + r;
        for (std::size_t s = 0; s < 2; ++s)
          for (int k = 0; k < 5; ++k) {
            const int want = leaf_rank(trained.trees[s][k], trained.questions, context);
            const HtsPdfRef got = find_hts_pdf(voice.streams[s].model, k + 2, context);
            EXPECT_EQ(got.tree, static_cast<std::size_t>(k));
            ASSERT_EQ(got.pdf, static_cast<std::size_t>(want)) << context << " " << s << " " << k;
            const HtsPdf& pdf = voice.streams[s].model.pdfs[got.tree][got.pdf];
            const StreamPdf& ours = trained.models.pdfs[s][k][want];
            EXPECT_FLOAT_EQ(pdf.mean[0], static_cast<float>(ours.mean(0)));
            EXPECT_FLOAT_EQ(pdf.variance[0], static_cast<float>(ours.variance(0)));
            EXPECT_FLOAT_EQ(pdf.msd_weight, s == 1 ? static_cast<float>(ours.weight) : 1.0f);
            deepest = std::max(deepest, trained.trees[s][k].nodes.size());
          }
        const HtsPdfRef d = find_hts_pdf(voice.duration, 2, context);
        EXPECT_EQ(d.pdf, static_cast<std::size_t>(
                             leaf_rank(trained.duration_tree, trained.questions, context)));
      }
  EXPECT_GE(deepest, 5u);  // the trees really branch
  EXPECT_TRUE(voice.streams[0].use_gv);
  EXPECT_FLOAT_EQ(voice.streams[0].gv.pdfs[0][0].mean[0],
                  static_cast<float>(trained.gv[0].mean(0)));
}

TEST(VoiceExport, TheFileReadsBackToTheSameVoice) {
  VoiceExportOptions settings;
  settings.sampling_frequency = 16000;
  settings.frame_period = 80;
  settings.stream_options = {"ALPHA=0.42"};
  settings.gv_off_context = {"*-q+*"};
  const HtsVoice voice = export_voice(small_voice(), settings);
  EXPECT_EQ(parse_htsvoice(format_htsvoice(voice), "voice"), voice);
  EXPECT_EQ(voice.frame_period, 80);
  EXPECT_EQ(voice.streams[0].option, "ALPHA=0.42");
  EXPECT_EQ(voice.streams[1].windows, hts_window_coefficients(1));
  EXPECT_EQ(hts_window_coefficients(3)[2], (std::vector<double>{1, -2, 1}));
}

}  // namespace
}  // namespace lasyn
