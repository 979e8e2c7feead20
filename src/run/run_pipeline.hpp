#pragma once

// `lasyn run`: the whole study in one command, on the embedded demo corpus or a given one.
//
//   corpus   the demo corpus generated into OUT/corpus (or --corpus DIR), and its statistics
//            (OUT/corpus-stats.json)
//   prepare  OUT/work/visual and OUT/work/audio (lasyn prepare)
//   train    both voices (lasyn train, 10 % held out)
//   synth    every utterance's motion and laughter (DSM excitation) into OUT/work/synth/visual
//            and OUT/work/synth/audio, scored against the originals (scores.csv)
//   stimuli  C1..C4 of every eligible laugh into OUT/stimuli (lasyn stimuli)
//   grids    a comparison grid and contact sheet per laugh into OUT/stimuli/grids (lasyn grid)
//   study    with --study: a perception study of the stimuli in OUT/study (lasyn study
//            init), ready for lasyn study serve; an existing study is never replaced
//   simulated-study  with --simulated-participants N: a study of the stimuli taken by N
//            simulated raters (lasyn study simulate) in OUT/simulated-study, never the real
//            one, and its analysis in OUT/simulated-analysis (lasyn study analyse)
//   report   OUT/report.html, and OUT/timings.json
// Stages whose outputs are up to date are skipped (run_stages.hpp); stimuli and grids keep
// their own books per video.
#include <cstddef>
#include <filesystem>
#include <optional>

#include "rendering/scene_setup.hpp"
#include "run/run_stages.hpp"

namespace lasyn {

struct RunOptions {
  std::optional<std::filesystem::path> corpus;  // none: the demo corpus, into OUT/corpus
  std::filesystem::path out = "lasyn-run";
  std::optional<int> utterances;  // of the demo corpus; default 12 (--quick: 8)
  // Tiny renders (64 x 48, 1 spp, 10 fps) and grids of two laughs: to see every stage work.
  bool quick = false;
  // Renders at the scene's own size; otherwise at half its width and height (a preview, four
  // times faster).
  bool full_size = false;
  std::optional<std::size_t> grids;    // laughs with grids; default: all (--quick: 2)
  std::filesystem::path scene;         // empty: the built-in scene
  RenderOverrides overrides;           // over the above
  bool study = false;                  // go on to lasyn study init
  std::filesystem::path study_design;  // empty: the paper's design
  int simulated_participants = 0;      // none: no simulated study
};

inline constexpr int kDefaultRunUtterances = 12;
inline constexpr int kQuickRunUtterances = 8;

std::vector<StageTiming> run_pipeline(const RunOptions& options);

}  // namespace lasyn
