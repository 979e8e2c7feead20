#include "formats/corpus_manifest.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"

namespace lasyn {
namespace {

using testing::HasSubstr;
using testing::ThrowsMessage;

TEST(CorpusManifest, RoundTrips) {
  CorpusManifest m;
  m.name = "test corpus";
  m.subject = "someone";
  m.audio_rate = 44100;
  m.units = "mm";
  m.markers = {"A", "B"};
  m.phones.vowels = {"a", "@"};
  m.utterances = {{"u1", "bvh/u1.bvh", "wav/u1.wav", "lab/u1.lab"},
                  {"u-2.x", "m/2.bvh", "a/2.wav", "l/2.lab"}};
  m.generator = {{"seed", 3}};
  const CorpusManifest back = parse_corpus_manifest(format_corpus_manifest(m), "c.json");
  EXPECT_EQ(back.name, m.name);
  EXPECT_EQ(back.subject, m.subject);
  EXPECT_EQ(back.audio_rate, 44100);
  EXPECT_EQ(back.units, "mm");
  EXPECT_EQ(back.markers, m.markers);
  EXPECT_EQ(back.phones.vowels, m.phones.vowels);
  ASSERT_EQ(back.utterances.size(), 2u);
  EXPECT_EQ(back.utterances[1].name, "u-2.x");
  EXPECT_EQ(back.utterances[1].bvh, "m/2.bvh");
  EXPECT_EQ(back.generator["seed"], 3);
}

TEST(CorpusManifest, DefaultsFileNamesFromUtteranceNames) {
  const CorpusManifest m =
      parse_corpus_manifest(R"({"utterances": [{"name": "laugh_7"}]})", "c.json");
  EXPECT_EQ(m.utterances[0].bvh, "bvh/laugh_7.bvh");
  EXPECT_EQ(m.utterances[0].wav, "wav/laugh_7.wav");
  EXPECT_EQ(m.utterances[0].lab, "lab/laugh_7.lab");
  EXPECT_EQ(m.audio_rate, 16000);
  EXPECT_EQ(m.motion_rate, 100);
  EXPECT_EQ(m.phones.category("hin"), PhoneSet::Category::Inhalation);
  EXPECT_EQ(m.phones.category("zz"), PhoneSet::Category::Unknown);
}

void expect_error(const std::string& text, const std::string& message) {
  EXPECT_THAT([&] { parse_corpus_manifest(text, "dir/corpus.json"); },
              ThrowsMessage<Error>(HasSubstr("dir/corpus.json: " + message)))
      << text;
}

TEST(CorpusManifest, RejectsMalformedInputNamingTheField) {
  expect_error("", "byte 0: not valid JSON");
  expect_error(R"({"utterances": [)", "byte 16: not valid JSON");
  expect_error("[]", "the top level must be an object");
  expect_error("{}", "\"utterances\" is missing");
  expect_error(R"({"utterances": []})", "\"utterances\" must be a non-empty array");
  expect_error(R"({"utterances": [{"name": "a/b"}]})", "\"utterances[0].name\" must use only");
  expect_error(R"({"utterances": [{"name": ".."}]})", "\"utterances[0].name\" must use only");
  expect_error(R"({"utterances": [{"name": "a"}, {"name": "a"}]})",
               "\"utterances[1].name\" repeats");
  expect_error(R"({"utterances": [{"name": "a", "wav": "../x.wav"}]})",
               "\"utterances[0].wav\" must be a path inside");
  expect_error(R"({"utterances": [{"name": "a", "bvh": "/etc/x"}]})",
               "\"utterances[0].bvh\" must be a path inside");
  expect_error(R"({"audio_rate": -1, "utterances": [{"name": "a"}]})",
               "\"audio_rate\" must be a positive number");
  expect_error(R"({"audio_rate": "16k", "utterances": [{"name": "a"}]})",
               "\"audio_rate\" must be a positive number");
  expect_error(R"({"units": "inch", "utterances": [{"name": "a"}]})",
               "\"units\" must be cm, mm or m");
  expect_error(R"({"format": "other", "utterances": [{"name": "a"}]})",
               "\"format\" must be \"lasyn-corpus\"");
  expect_error(R"({"phones": {"vowels": [1]}, "utterances": [{"name": "a"}]})",
               "\"phones.vowels\" must be an array");
  expect_error(R"({"utterances": [3]})", "\"utterances[0]\" must be an object");
}

}  // namespace
}  // namespace lasyn
