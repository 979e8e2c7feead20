#include "study/spoken_text.hpp"

#include <espeak-ng/speak_lib.h>

#include <mutex>

#include "core/error.hpp"

namespace lasyn {
namespace {

std::vector<float>* g_samples = nullptr;  // espeak-ng's callback takes no context of its own

int collect(short* samples, int count, espeak_EVENT*) {
  for (int i = 0; i < count; ++i) g_samples->push_back(static_cast<float>(samples[i]) / 32768.0f);
  return 0;  // go on
}

}  // namespace

Audio spoken_text(const std::string& text) {
  // espeak-ng is one global synthesizer.
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  const int rate =
      espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr, espeakINITIALIZE_DONT_EXIT);
  if (rate <= 0) throw Error("espeak-ng cannot start (is espeak-ng-data installed?)");
  Audio audio;
  audio.sample_rate = rate;
  audio.samples.assign(static_cast<std::size_t>(rate / 4), 0.0f);
  g_samples = &audio.samples;
  espeak_SetSynthCallback(collect);
  const espeak_ERROR result = espeak_SetVoiceByName("en") == EE_OK
                                  ? espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0,
                                                 espeakCHARS_UTF8, nullptr, nullptr)
                                  : EE_INTERNAL_ERROR;
  espeak_Synchronize();
  espeak_Terminate();
  g_samples = nullptr;
  if (result != EE_OK) throw Error("espeak-ng could not speak \"" + text + "\"");
  audio.samples.insert(audio.samples.end(), static_cast<std::size_t>(rate / 2), 0.0f);
  return audio;
}

}  // namespace lasyn
