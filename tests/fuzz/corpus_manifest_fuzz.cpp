// corpus.json: whatever parse_corpus_manifest accepts, format_corpus_manifest must write and
// parse_corpus_manifest must read back with the same content.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "formats/corpus_manifest.hpp"

namespace {

bool same(const lasyn::CorpusManifest& a, const lasyn::CorpusManifest& b) {
  if (a.utterances.size() != b.utterances.size()) return false;
  for (std::size_t i = 0; i < a.utterances.size(); ++i) {
    const auto &x = a.utterances[i], &y = b.utterances[i];
    if (x.name != y.name || x.bvh != y.bvh || x.wav != y.wav || x.lab != y.lab) return false;
  }
  return a.name == b.name && a.subject == b.subject && a.audio_rate == b.audio_rate &&
         a.motion_rate == b.motion_rate && a.units == b.units && a.markers == b.markers &&
         a.phones.vowels == b.phones.vowels && a.phones.silence == b.phones.silence &&
         a.generator == b.generator;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lasyn::CorpusManifest manifest;
  try {
    manifest = lasyn::parse_corpus_manifest(text, "corpus.json");
  } catch (const lasyn::Error&) {
    return 0;
  }
  if (!same(lasyn::parse_corpus_manifest(lasyn::format_corpus_manifest(manifest), "formatted.json"),
            manifest)) {
    std::abort();
  }
  return 0;
}
