#include "formats/work_layout.hpp"

#include <gtest/gtest.h>

#include "tests/unit/error_text.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;

TEST(WorkLayout, ARunKeepsEverythingUnderItsDirectory) {
  const WorkLayout run = WorkLayout::of_run("out", std::nullopt);
  EXPECT_EQ(run.corpus, fs::path("out/corpus"));
  EXPECT_EQ(run.visual().model(), fs::path("out/work/visual/model.json"));
  EXPECT_EQ(run.audio().voice().htsvoice(), fs::path("out/work/audio/voice/voice.htsvoice"));
  EXPECT_EQ(run.visual().label("laugh_001"), fs::path("out/work/visual/lab/laugh_001.lab"));
  EXPECT_EQ(run.audio().observation("laugh_001"), fs::path("out/work/audio/cmp/laugh_001.cmp"));
  EXPECT_EQ(run.synth_visual, fs::path("out/work/synth/visual"));
  EXPECT_EQ(run.synthesized("audio"), fs::path("out/work/synth/audio"));
  EXPECT_EQ(run.stimuli_manifest(), fs::path("out/stimuli/manifest.json"));
  EXPECT_EQ(run.grids, fs::path("out/stimuli/grids"));
  EXPECT_EQ(run.report(), fs::path("out/report.html"));
  EXPECT_EQ(run.stage_keys(), fs::path("out/stages"));
}

TEST(WorkLayout, AGivenCorpusStaysWhereItIs) {
  const WorkLayout run = WorkLayout::of_run("out", fs::path("/data/laughs"));
  EXPECT_EQ(run.corpus, fs::path("/data/laughs"));
  EXPECT_EQ(run.corpus_truth(), fs::path("/data/laughs/truth"));
  EXPECT_EQ(run.work, fs::path("out/work"));
}

TEST(WorkLayout, AWorkDirectoryAloneHasNoStimuli) {
  const WorkLayout work = WorkLayout::of_work("c", "w");
  EXPECT_EQ(work.modality("visual").dir, fs::path("w/visual"));
  EXPECT_TRUE(work.stimuli.empty());
  EXPECT_TRUE(work.run.empty());
  EXPECT_EQ(error_of([&] { work.modality("haptic"); }),
            "unknown modality 'haptic' (visual or audio)");
}

}  // namespace
}  // namespace lasyn
