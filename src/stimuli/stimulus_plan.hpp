#pragma once

// Which laughs become stimuli, from which files, and which shard of a batch renders each.
//
// Eligibility, as in the paper (section 4.1: 190 of AV-LASYN's 251 laughs): an utterance is
// left out when it has no sound at all (its phonetic transcription is silence only: a smile)
// or when its visual transcription (WORK/visual/lab) has fewer than three classes, which the
// paper excluded to avoid errors in HMM training.
//
// Every condition of a laugh lasts as long as its original audio; the synthesized audio is
// padded with silence or cut to that length (synthesis with forced durations makes them agree
// to within a frame).
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "formats/stimulus_manifest.hpp"
#include "formats/work_layout.hpp"

namespace lasyn {

struct StimulusLaugh {
  std::string name;
  std::filesystem::path original_motion, original_audio, synthesized_motion, synthesized_audio;
  double seconds = 0;  // the original audio's duration
};

struct StimulusPlan {
  std::vector<StimulusLaugh> laughs;  // eligible, in corpus order
  std::vector<LeftOutUtterance> left_out;
  std::size_t utterances = 0;  // in the corpus
};

// Throws Error naming the file for an unreadable transcription or audio, or a synthesized file
// missing for an eligible laugh.
StimulusPlan plan_stimuli(const WorkLayout& layout);

// The laughs (indices into plan.laughs, ascending) of shard `index` of `count` (1-based).
// Laughs are dealt longest first to the least-loaded shard (ties: the lower shard), so shards
// differ by at most one laugh's cost; the deal depends on the plan alone, so every shard of a
// batch computes the same one, and the shards together hold every laugh exactly once.
std::vector<std::size_t> shard_laughs(const StimulusPlan& plan, int index, int count);

// "I/N" with 1 <= I <= N. Throws Error otherwise.
std::pair<int, int> parse_shard(const std::string& text);

}  // namespace lasyn
