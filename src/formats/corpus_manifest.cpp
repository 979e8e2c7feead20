#include "formats/corpus_manifest.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "core/error.hpp"
#include "core/files.hpp"
#include "formats/json_document.hpp"

namespace lasyn {

using nlohmann::json;

PhoneSet::Category PhoneSet::category(std::string_view phone) const {
  auto in = [phone](const std::vector<std::string>& names) {
    return std::find(names.begin(), names.end(), phone) != names.end();
  };
  if (in(silence)) return Category::Silence;
  if (in(vowels)) return Category::Vowel;
  if (in(nasals)) return Category::Nasal;
  if (in(exhalations)) return Category::Exhalation;
  if (in(inhalations)) return Category::Inhalation;
  return Category::Unknown;
}

namespace {

// Reads fields of one JSON object, naming the field path in every error.
class Fields {
 public:
  Fields(const json& object, std::string path, const std::string& file)
      : object_(object), path_(std::move(path)), file_(file) {
    if (!object_.is_object()) fail("", "must be an object");
  }

  std::string text(const char* key, std::string fallback = {}, bool required = false) const {
    const json* value = find(key, required);
    if (!value) return fallback;
    if (!value->is_string() || value->get_ref<const std::string&>().empty()) {
      fail(key, "must be a non-empty string");
    }
    return value->get<std::string>();
  }

  double positive(const char* key, double fallback) const {
    const json* value = find(key, false);
    if (!value) return fallback;
    if (!value->is_number() || !(value->get<double>() > 0) ||
        !std::isfinite(value->get<double>())) {
      fail(key, "must be a positive number");
    }
    return value->get<double>();
  }

  std::vector<std::string> names(const char* key, std::vector<std::string> fallback) const {
    const json* value = find(key, false);
    if (!value) return fallback;
    if (!value->is_array()) fail(key, "must be an array of strings");
    std::vector<std::string> result;
    for (const json& item : *value) {
      if (!item.is_string() || item.get_ref<const std::string&>().empty()) {
        fail(key, "must be an array of non-empty strings");
      }
      result.push_back(item.get<std::string>());
    }
    return result;
  }

  const json* find(const char* key, bool required) const {
    auto it = object_.find(key);
    if (it == object_.end()) {
      if (required) fail(key, "is missing");
      return nullptr;
    }
    return &*it;
  }

  [[noreturn]] void fail(std::string_view key, const std::string& message) const {
    std::string where = path_;
    if (!key.empty()) where += (where.empty() ? "" : ".") + std::string(key);
    throw Error(file_, (where.empty() ? "the top level" : "\"" + where + "\"") + " " + message);
  }

 private:
  const json& object_;
  std::string path_;
  const std::string& file_;
};

PhoneSet parse_phone_set(const Fields& top, const std::string& file) {
  PhoneSet phones;
  const json* value = top.find("phones", false);
  if (!value) return phones;
  const Fields f(*value, "phones", file);
  phones.silence = f.names("silence", phones.silence);
  phones.vowels = f.names("vowels", phones.vowels);
  phones.nasals = f.names("nasals", phones.nasals);
  phones.exhalations = f.names("exhalations", phones.exhalations);
  phones.inhalations = f.names("inhalations", phones.inhalations);
  return phones;
}

// Utterance names become file names; keep them to a portable, path-free alphabet.
bool valid_name(const std::string& name) {
  return !name.empty() && name.size() <= 200 && name != "." && name != ".." &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
         });
}

bool valid_relative_path(const std::string& path) {
  const std::filesystem::path p(path);
  if (p.empty() || p.is_absolute()) return false;
  return std::none_of(p.begin(), p.end(),
                      [](const std::filesystem::path& part) { return part == ".."; });
}

std::vector<CorpusUtterance> parse_utterances(const Fields& top, const std::string& file) {
  const json* list = top.find("utterances", true);
  if (!list->is_array() || list->empty()) top.fail("utterances", "must be a non-empty array");
  std::vector<CorpusUtterance> utterances;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const Fields f((*list)[i], fmt::format("utterances[{}]", i), file);
    CorpusUtterance u;
    u.name = f.text("name", {}, true);
    if (!valid_name(u.name)) f.fail("name", "must use only letters, digits, '_', '-' and '.'");
    if (!seen.insert(u.name).second) f.fail("name", "repeats utterance \"" + u.name + "\"");
    u.bvh = f.text("bvh", "bvh/" + u.name + ".bvh");
    u.wav = f.text("wav", "wav/" + u.name + ".wav");
    u.lab = f.text("lab", "lab/" + u.name + ".lab");
    for (const auto& [key, path] : {std::pair{"bvh", u.bvh}, {"wav", u.wav}, {"lab", u.lab}}) {
      if (!valid_relative_path(path)) f.fail(key, "must be a path inside the corpus directory");
    }
    utterances.push_back(std::move(u));
  }
  return utterances;
}

}  // namespace

CorpusManifest parse_corpus_manifest(std::string_view text, const std::string& file) {
  const json root = parse_json_document(text, file);
  const Fields top(root, "", file);
  if (top.text("format", "lasyn-corpus") != "lasyn-corpus") {
    top.fail("format", "must be \"lasyn-corpus\"");
  }
  CorpusManifest m;
  m.name = top.text("name", "corpus");
  m.subject = top.text("subject", "unknown");
  m.audio_rate = top.positive("audio_rate", m.audio_rate);
  m.motion_rate = top.positive("motion_rate", m.motion_rate);
  m.units = top.text("units", m.units);
  if (m.units != "cm" && m.units != "mm" && m.units != "m")
    top.fail("units", "must be cm, mm or m");
  m.markers = top.names("markers", {});
  m.phones = parse_phone_set(top, file);
  m.utterances = parse_utterances(top, file);
  if (const json* generator = top.find("generator", false)) m.generator = *generator;
  return m;
}

CorpusManifest read_corpus_manifest(const std::filesystem::path& corpus_dir) {
  const std::filesystem::path path = corpus_dir / kCorpusManifestName;
  return parse_corpus_manifest(read_file(path), path.string());
}

std::string format_corpus_manifest(const CorpusManifest& m) {
  json utterances = json::array();
  for (const CorpusUtterance& u : m.utterances) {
    utterances.push_back({{"name", u.name}, {"bvh", u.bvh}, {"wav", u.wav}, {"lab", u.lab}});
  }
  json root = {
      {"format", "lasyn-corpus"},
      {"name", m.name},
      {"subject", m.subject},
      {"audio_rate", m.audio_rate},
      {"motion_rate", m.motion_rate},
      {"units", m.units},
      {"markers", m.markers},
      {"phones",
       {{"silence", m.phones.silence},
        {"vowels", m.phones.vowels},
        {"nasals", m.phones.nasals},
        {"exhalations", m.phones.exhalations},
        {"inhalations", m.phones.inhalations}}},
      {"utterances", utterances},
  };
  if (!m.generator.is_null()) root["generator"] = m.generator;
  return root.dump(2) + "\n";
}

void write_corpus_manifest(const std::filesystem::path& corpus_dir, const CorpusManifest& m) {
  write_file(corpus_dir / kCorpusManifestName, format_corpus_manifest(m));
}

}  // namespace lasyn
