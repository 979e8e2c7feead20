#include "formats/work_layout.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace lasyn {
namespace fs = std::filesystem;

fs::path ModalityFiles::label(const std::string& utterance) const {
  return labels() / (utterance + ".lab");
}

fs::path ModalityFiles::observation(const std::string& utterance) const {
  return observations() / (utterance + ".cmp");
}

WorkLayout WorkLayout::of_run(const fs::path& out, const std::optional<fs::path>& corpus) {
  WorkLayout layout = of_work(corpus.value_or(out / "corpus"), out / "work");
  layout.stimuli = out / "stimuli";
  layout.grids = layout.stimuli / "grids";
  layout.study = out / "study";
  layout.run = out;
  return layout;
}

WorkLayout WorkLayout::of_work(const fs::path& corpus, const fs::path& work) {
  WorkLayout layout;
  layout.corpus = corpus;
  layout.work = work;
  layout.synth_visual = work / "synth" / "visual";
  layout.synth_audio = work / "synth" / "audio";
  return layout;
}

ModalityFiles WorkLayout::modality(const std::string& name) const {
  if (name == "visual") return visual();
  if (name == "audio") return audio();
  throw Error(fmt::format("unknown modality '{}' (visual or audio)", name));
}

const fs::path& WorkLayout::synthesized(const std::string& modality) const {
  if (modality == "visual") return synth_visual;
  if (modality == "audio") return synth_audio;
  throw Error(fmt::format("unknown modality '{}' (visual or audio)", modality));
}

}  // namespace lasyn
