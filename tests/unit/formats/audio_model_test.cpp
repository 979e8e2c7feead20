#include "formats/audio_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "core/error.hpp"

namespace lasyn {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

AudioModel model_48k() {
  AudioModel m;
  m.sample_rate = 48000;
  m.frame_period = 240;
  m.window_length = 1200;
  m.spectrum = "mcep";
  m.order = 39;
  m.alpha = 0.55;
  m.min_f0 = 1.0 / 3 + 60;
  m.max_f0 = 800;
  m.voicing_threshold = 0.6;
  m.corpus = "/data/av-lasyn";
  m.pause_units = {"sil", "pau"};
  m.min_pause_seconds = 0.25;
  return m;
}

TEST(AudioModel, RoundTripsEveryField) {
  const AudioModel m = model_48k();
  const std::string text = format_audio_model(m);
  const AudioModel back = parse_audio_model(text, "model.json");
  EXPECT_EQ(back.sample_rate, 48000);
  EXPECT_EQ(back.frame_period, 240);
  EXPECT_EQ(back.window_length, 1200);
  EXPECT_EQ(back.spectrum, "mcep");
  EXPECT_EQ(back.order, 39);
  EXPECT_EQ(back.alpha, 0.55);
  EXPECT_EQ(back.min_f0, m.min_f0);  // bit-exact: shortest round-trip text
  EXPECT_EQ(back.max_f0, 800);
  EXPECT_EQ(back.voicing_threshold, 0.6);
  EXPECT_EQ(back.corpus, "/data/av-lasyn");
  EXPECT_EQ(back.pause_units, (std::vector<std::string>{"sil", "pau"}));
  EXPECT_EQ(back.min_pause_seconds, 0.25);
  EXPECT_EQ(back.frame_rate(), 200);
  EXPECT_EQ(format_audio_model(back), text);
}

// Each edit of a valid document and the field its error must name.
TEST(AudioModel, ErrorsNameTheFileAndTheField) {
  const json good = json::parse(format_audio_model(model_48k()));
  const auto error_for = [&](const std::function<void(json&)>& edit) {
    json doc = good;
    edit(doc);
    try {
      parse_audio_model(doc.dump(), "work/audio/model.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_for([](json& d) { d["format"] = "lasyn-visual-model"; }),
              HasSubstr("work/audio/model.json: /format: must be \"lasyn-audio-model\""));
  EXPECT_THAT(error_for([](json& d) { d["version"] = 2; }), HasSubstr("/version: must be 1"));
  EXPECT_THAT(error_for([](json& d) { d.erase("order"); }), HasSubstr("/order: is missing"));
  EXPECT_THAT(error_for([](json& d) { d["extra"] = 1; }),
              HasSubstr("/extra: is not a field of an audio model"));
  EXPECT_THAT(error_for([](json& d) { d["spectrum"] = "straight"; }),
              HasSubstr("/spectrum: must be \"cheaptrick\" or \"mcep\""));
  EXPECT_THAT(error_for([](json& d) { d["alpha"] = 1.0; }),
              HasSubstr("/alpha: must lie strictly between -1 and 1"));
  EXPECT_THAT(error_for([](json& d) { d["frame_period"] = 1201; }),
              HasSubstr("/frame_period: must be between 1 and 1200"));
  EXPECT_THAT(error_for([](json& d) { d["order"] = 3.5; }),
              HasSubstr("/order: must be a whole number"));
  EXPECT_THAT(error_for([](json& d) { d["f0"]["max"] = 50; }),
              HasSubstr("/f0/max: must exceed /f0/min"));
  EXPECT_THAT(error_for([](json& d) { d["f0"]["voicing_threshold"] = 1; }),
              HasSubstr("/f0/voicing_threshold: must be below 1"));
  EXPECT_THAT(error_for([](json& d) { d["contexts"]["pause_units"] = {""}; }),
              HasSubstr("/contexts/pause_units/0: must be a non-empty string"));
  EXPECT_THAT(error_for([](json& d) { d["contexts"]["min_pause_seconds"] = -1; }),
              HasSubstr("/contexts/min_pause_seconds: must not be negative"));
  EXPECT_THAT(error_for([](json& d) { d["corpus"] = 3; }),
              HasSubstr("/corpus: must be a non-empty string"));
}

TEST(AudioModel, RejectsTextThatIsNotJson) {
  EXPECT_THROW(parse_audio_model("{\"format\": ", "m.json"), Error);
  EXPECT_THROW(parse_audio_model("[]", "m.json"), Error);
}

}  // namespace
}  // namespace lasyn
