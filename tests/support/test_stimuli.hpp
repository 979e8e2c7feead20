#pragma once

// A stimuli directory for the study's tests and its load benchmark: `laughs` laughs x C1..C4,
// each "video" bytes that name it, padded to `bytes` (the server never decodes them), with its
// manifest.json. Header-only: its users link the formats library already.
#include <fmt/format.h>

#include <filesystem>

#include "core/files.hpp"
#include "core/sha256.hpp"
#include "formats/stimulus_manifest.hpp"

namespace lasyn::testing_support {

inline StimulusManifest write_test_stimuli(const std::filesystem::path& dir, int laughs,
                                           std::size_t bytes_per_video = 0) {
  StimulusManifest manifest;
  manifest.corpus = "corpus";
  manifest.work = "work";
  manifest.scene = "built-in";
  for (const char* c : {"C1", "C2", "C3", "C4"})
    manifest.conditions.push_back({c, c[1] == '3' || c[1] == '4', c[1] == '2' || c[1] == '4'});
  manifest.utterances = manifest.eligible = static_cast<std::size_t>(laughs);
  for (int laugh = 1; laugh <= laughs; ++laugh) {
    for (const ManifestCondition& c : manifest.conditions) {
      StimulusRecord r;
      r.condition = c.name;
      r.utterance = fmt::format("laugh_{:03}", laugh);
      r.file = c.name + "/" + r.utterance + ".mp4";
      std::string bytes = fmt::format("not a video: {} {}", c.name, r.utterance);
      for (std::uint32_t x = static_cast<std::uint32_t>(laugh); bytes.size() < bytes_per_video;) {
        x = x * 1664525u + 1013904223u;  // incompressible, unlike a run of one byte
        bytes += static_cast<char>(x >> 24);
      }
      write_file(dir / r.file, bytes);
      r.motion = c.synthesized_motion ? "synthesized" : "original";
      r.audio = c.synthesized_audio ? "synthesized" : "original";
      r.motion_source = r.audio_source = "source";
      r.recipe = r.sha256 = sha256_hex(bytes);
      r.bytes = bytes.size();
      r.seconds = 2.5;
      r.frames = 62;
      r.width = 64;
      r.height = 48;
      r.spp = 1;
      r.fps = 25;
      r.scene = "built-in";
      r.lasyn_version = "test";
      manifest.videos.push_back(r);
    }
  }
  write_stimulus_manifest(dir, manifest);
  return manifest;
}

}  // namespace lasyn::testing_support
