#pragma once

// The eigenresidual of a voice as stored with it: the deterministic part of the DSM excitation
// (Drugman, Wilfart and Dutoit 2009), a two-period residual frame normalised in pitch and
// energy. It is sampled at `sample_rate` as if the voice spoke at `normalised_f0`: one period
// is N = round(sample_rate / normalised_f0) samples, the waveform has 2 N, and its sample N is
// the glottal closure instant (GCI). Synthesis resamples it to each period it needs.
//
// Text file, so that it can be read and plotted by hand:
//     lasyn-eigenresidual SAMPLE_RATE NORMALISED_F0 LENGTH
//     VALUE            (LENGTH lines, one value each)
// The header's numbers are written exactly (shortest round-trip text); the values with nine
// significant digits (%.9g), ample for a waveform and a fixed point of reading and writing.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

inline constexpr std::string_view kEigenresidualMagic = "lasyn-eigenresidual";

struct Eigenresidual {
  std::vector<double> waveform;  // 2 N values, GCI at index N
  double sample_rate = 0;        // Hz
  double normalised_f0 = 0;      // Hz; N = round(sample_rate / normalised_f0)

  // Samples in one normalised period, N.
  std::size_t period() const { return waveform.size() / 2; }
};

// Throws Error(file, line, ...) for a wrong magic word, a header with missing, extra or
// non-finite fields, a sample rate or F0 that is not positive, a length that is not
// 2 round(sample_rate / normalised_f0) with N >= 2, a value line that is not exactly one finite
// number, or fewer or more values than the header announces.
Eigenresidual parse_eigenresidual(std::string_view text, const std::string& file);
Eigenresidual read_eigenresidual(const std::filesystem::path& path);

// Throws Error for an eigenresidual that parse_eigenresidual would reject, so that no
// unreadable file is ever written.
std::string format_eigenresidual(const Eigenresidual& eigenresidual);
void write_eigenresidual(const std::filesystem::path& path,
                         const Eigenresidual& eigenresidual);  // atomic

}  // namespace lasyn
