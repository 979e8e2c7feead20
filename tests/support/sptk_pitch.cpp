#include "tests/support/sptk_pitch.hpp"

#include <string>

#include "tests/support/command.hpp"
#include "tests/support/float32_file.hpp"

namespace lasyn::testing_support {

std::vector<double> sptk_pitch(const std::vector<float>& samples, double rate, SptkPitch algorithm,
                               const std::filesystem::path& scratch, int shift, double min_f0,
                               double max_f0) {
  std::filesystem::create_directories(scratch);
  const std::filesystem::path in = scratch / "pitch_in.f32", out = scratch / "pitch_out.f32";
  std::vector<float> scaled(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) scaled[i] = samples[i] * 32768.0f;
  write_float32(in, scaled);
  run_checked("sptk pitch -a " + std::to_string(static_cast<int>(algorithm)) + " -s " +
              std::to_string(rate / 1000.0) + " -p " + std::to_string(shift) + " -L " +
              std::to_string(min_f0) + " -H " + std::to_string(max_f0) + " -o 1 " +
              shell_quoted(in.string()) + " > " + shell_quoted(out.string()));
  std::vector<double> f0 = read_float32_as_double(out);
  if (algorithm == SptkPitch::Rapt && !f0.empty()) {
    f0.insert(f0.begin(), 0.0);
    f0.pop_back();
  }
  return f0;
}

}  // namespace lasyn::testing_support
