#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

// corpus.json: what a corpus directory holds. Layout of a corpus (the demo one or a user's):
//   corpus.json   this manifest
//   bvh/NAME.bvh  facial motion: head pose + markers (face_bvh.hpp)
//   wav/NAME.wav  audio
//   lab/NAME.lab  audio phonetic transcription (HTK labels)
//   truth/        optional ground truth (generated corpora only)

// The phone inventory by phonetic category, so that statistics (syllables, bouts, audible time)
// work for any phone set. A syllable nucleus is a vowel or nasal, or an exhalation standing
// alone (a voiceless syllable).
struct PhoneSet {
  std::vector<std::string> silence{"sil"};
  std::vector<std::string> vowels{"a", "e", "i", "o", "ax"};
  std::vector<std::string> nasals{"m"};
  std::vector<std::string> exhalations{"h"};
  std::vector<std::string> inhalations{"hin"};

  enum class Category { Silence, Vowel, Nasal, Exhalation, Inhalation, Unknown };
  Category category(std::string_view phone) const;
};

struct CorpusUtterance {
  std::string name;
  std::string bvh, wav, lab;  // paths relative to the corpus directory
};

struct CorpusManifest {
  std::string name;
  std::string subject;
  double audio_rate = 16000;  // Hz
  double motion_rate = 100;   // frames per second
  std::string units = "cm";   // marker coordinates
  std::vector<std::string> markers;
  PhoneSet phones;
  std::vector<CorpusUtterance> utterances;
  nlohmann::json generator;  // how a generated corpus was made (seed, sizes); null otherwise
};

inline constexpr std::string_view kCorpusManifestName = "corpus.json";

// Throws Error naming the file and the offending field or byte offset.
CorpusManifest parse_corpus_manifest(std::string_view text, const std::string& file);
CorpusManifest read_corpus_manifest(const std::filesystem::path& corpus_dir);
std::string format_corpus_manifest(const CorpusManifest& manifest);
void write_corpus_manifest(const std::filesystem::path& corpus_dir, const CorpusManifest& manifest);

}  // namespace lasyn
