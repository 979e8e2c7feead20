#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace lasyn {

// How much an F0 change between consecutive voiced frames costs, as a function of
// d = ln(f_now / f_before): linear * |d| + quadratic * d^2. The quadratic part makes a jump
// dearer than a glide over the same interval, which is what separates an octave error (one
// frame, d = ln 2) from the fast but gradual F0 movements of laughter.
struct PitchTrackingWeights {
  double linear = 0;
  double quadratic = 0;
};

// One voiced hypothesis for a frame: a candidate F0 and the cost of believing it on this
// frame's evidence alone (lower is better).
struct PitchCandidate {
  double f0 = 0;  // Hz, > 0
  double local_cost = 0;
};

// The per-frame hypotheses a pitch tracker chooses from: every frame may be unvoiced or take
// one of its voiced candidates. Stored flat, as a long recording has hundreds of thousands
// of frames.
class PitchLattice {
 public:
  // Appends the next frame. `onset_cost` is the price of entering voicing at this frame
  // (unvoiced at the previous frame), `offset_cost` that of leaving it; both are ignored for
  // the first frame. Throws lasyn::Error on a non-positive F0, a non-finite cost or more than
  // 65535 candidates.
  void add_frame(std::span<const PitchCandidate> candidates, double unvoiced_cost,
                 double onset_cost, double offset_cost);

  std::size_t frame_count() const { return unvoiced_cost_.size(); }

 private:
  friend std::vector<double> track_pitch(const PitchLattice&, const PitchTrackingWeights&);

  std::vector<double> f0_;                // per candidate, all frames back to back
  std::vector<double> log_f0_;            // per candidate
  std::vector<double> local_cost_;        // per candidate
  std::vector<std::size_t> first_ = {0};  // frame i owns candidates [first_[i], first_[i + 1])
  std::vector<double> unvoiced_cost_;
  std::vector<double> onset_cost_;
  std::vector<double> offset_cost_;
};

// The cheapest path through the lattice (Viterbi): F0 in Hz per frame, 0 where unvoiced.
// Ties go to the unvoiced state, then to the earlier candidate, so the result is
// deterministic.
std::vector<double> track_pitch(const PitchLattice& lattice, const PitchTrackingWeights& weights);

}  // namespace lasyn
