// What `lasyn synth --modality audio` prints, and OUT/scores.csv.
#include <fmt/format.h>

#include "synthesis/audio_synthesis.hpp"

namespace lasyn {
namespace {

std::string distortion_row(const char* name, const AudioDistortion& d) {
  return fmt::format("    {:<22} {:>8.2f} {:>10.1f} {:>9.1f}%   (V->U {}, U->V {} of {} frames)\n",
                     name, d.mcd_db(), d.f0_rmse_cents(), 100 * d.voicing_error(),
                     d.voiced_to_unvoiced, d.unvoiced_to_voiced, d.voicing_frames);
}

std::string buzziness_rows(const AudioSynthesisResult& r, const AudioScores& s) {
  std::string out = fmt::format(
      "    harmonic-to-noise ratio above the maximum voiced frequency, voiced frames:\n"
      "      original              {:>6.2f} dB ({} frames)\n",
      s.original.mean_db(), s.original.frames);
  for (std::size_t e = 0; e < s.vocoded.size(); ++e)
    out += fmt::format("      {:<21} {:>6.2f} dB ({} frames)\n",
                       std::string(excitation_name(r.excitations[e])) + " excitation",
                       s.vocoded[e].mean_db(), s.vocoded[e].frames);
  return out;
}

double real_time_factor(double seconds, double audio_seconds) {
  return audio_seconds > 0 ? seconds / audio_seconds : 0;
}

std::string csv_distortion(const AudioDistortion& d) {
  return fmt::format(",{:.4f},{:.2f},{:.5f}", d.mcd_db(), d.f0_rmse_cents(), d.voicing_error());
}

}  // namespace

std::string format_audio_synthesis_summary(const AudioSynthesisResult& r) {
  const double seconds = double(r.samples) / r.sample_rate;
  std::string out = fmt::format(
      "audio synthesis -> {}\n  {} utterances, {} frames ({:.1f} s of audio at {:g} Hz) written "
      "as WAV",
      r.out_dir.string(), r.utterances.size(), r.frames, seconds, r.sample_rate);
  std::size_t clipped = 0;
  for (const AudioUtteranceSynthesis& u : r.utterances) clipped += u.clipped;
  out += clipped ? fmt::format(" ({} samples clipped)\n", clipped) : "\n";
  for (const AudioSetScores& s : r.scores) {
    out += fmt::format("  against the originals, {} ({} utterances; laughter frames only):\n",
                       s.set, s.utterances);
    out += fmt::format("    {:<22} {:>8} {:>10} {:>10}\n", "", "MCD dB", "F0 RMSE", "voicing");
    out += fmt::format("    {:<22} {:>8} {:>10} {:>10}\n", "", "(no c0)", "cents", "error");
    out += distortion_row("synthesized (HSMM)", s.scores.synthesized);
    out += distortion_row("phone mean", s.scores.baseline);
    out += buzziness_rows(r, s.scores);
  }
  out += fmt::format("  time: {:.2f} s in all; real-time factor on one thread: generation {:.4f}",
                     r.seconds_total, real_time_factor(r.seconds_generating, seconds));
  for (std::size_t e = 0; e < r.excitations.size(); ++e)
    out += fmt::format(", {} vocoding {:.4f}", excitation_name(r.excitations[e]),
                       real_time_factor(r.seconds_vocoding[e], seconds));
  return out + "\n";
}

std::string audio_synthesis_scores_csv(const AudioSynthesisResult& r) {
  std::string out =
      "utterance,set,frames,samples,mcd_db,f0_rmse_cents,voicing_error,baseline_mcd_db,"
      "baseline_f0_rmse_cents,baseline_voicing_error,original_hnr_db";
  for (Excitation e : r.excitations) out += fmt::format(",{}_hnr_db", excitation_name(e));
  out += "\n";
  for (const AudioUtteranceSynthesis& u : r.utterances) {
    if (!u.scores) continue;
    out += fmt::format("{},{},{},{}", u.name, u.set, u.frames, u.samples);
    out += csv_distortion(u.scores->synthesized) + csv_distortion(u.scores->baseline);
    out += fmt::format(",{:.3f}", u.scores->original.mean_db());
    for (const HarmonicNoiseTotals& h : u.scores->vocoded)
      out += fmt::format(",{:.3f}", h.mean_db());
    out += "\n";
  }
  return out;
}

}  // namespace lasyn
