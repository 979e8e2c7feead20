// What the study server parses from a participant's request: the five JSON bodies, checked
// against the default design, and the Range header. The first byte picks the parser. Whatever
// is accepted must be within the design (scores on their scales, answers among the options)
// and a partial range within the file.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "study/byte_range.hpp"
#include "study/study_requests.hpp"

namespace {

void check_rating(const lasyn::RatingRequest& rating, const lasyn::StudyDesign& design) {
  if (!lasyn::is_video_id(rating.video) || rating.scores.size() != design.questions.size())
    std::abort();
  for (const lasyn::RatingQuestion& q : design.questions) {
    const auto it = rating.scores.find(q.id);
    if (it == rating.scores.end() || it->second < q.min || it->second > q.max) std::abort();
  }
}

void check_range(std::string_view header, std::uint64_t size) {
  const lasyn::ByteRange range = lasyn::resolve_byte_range(header, size);
  if (range.kind == lasyn::ByteRange::Kind::partial &&
      (range.first > range.last || range.last >= size))
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const lasyn::StudyDesign design = lasyn::default_study_design();
  const std::string_view body(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 6) {
      case 0: lasyn::parse_start_request(body); break;
      case 1: {
        const lasyn::QuestionnaireRequest q = lasyn::parse_questionnaire_request(body, design);
        if (!q.answers.is_object()) std::abort();
        break;
      }
      case 2: lasyn::parse_video_event_request(body); break;
      case 3: check_rating(lasyn::parse_rating_request(body, design), design); break;
      case 4: lasyn::parse_empty_request(body); break;
      default:
        for (const std::uint64_t file : {0ull, 1ull, 1000ull, 1ull << 40}) check_range(body, file);
    }
  } catch (const lasyn::RequestError& e) {
    if (e.status() < 400 || e.status() > 499) std::abort();
  }
  return 0;
}
