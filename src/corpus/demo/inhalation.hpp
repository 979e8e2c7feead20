#pragma once

#include <cstddef>
#include <vector>

#include "core/rng.hpp"

namespace lasyn {

// The noisy ingressive breath that ends a bout of laughter: turbulence at the narrowed glottis
// drawn inwards, band-limited, with two broad spectral peaks that wander slowly as the tract
// moves, a slow attack and a slower decay. About one in seven also carries a faint whistle-like
// voiced "whoop" far above the laugh's F0; it is kept weak (well below the noise) because the
// corpus's pitch ground truth counts inhalations as unvoiced.
//
// Returns `samples` samples whose RMS over the inhalation is `level` times kInhalationRms.
std::vector<double> synthesize_inhalation(std::size_t samples, double level, double sample_rate,
                                          Rng& rng);

// RMS of an inhalation of level 1, in full-scale units.
constexpr double kInhalationRms = 0.12;

}  // namespace lasyn
