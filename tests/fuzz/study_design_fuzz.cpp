// Study designs: whatever parse_study_design accepts is a design the server can run (scales
// with one label per point, scores of the quality checks on every scale), and it reads back
// the same from what study_design_json writes of it.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "study/study_design.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lasyn::StudyDesign design;
  try {
    design = lasyn::parse_study_design(text, "design.json");
  } catch (const lasyn::Error&) {
    return 0;
  }
  if (design.questions.empty() || design.videos_per_participant < 1) std::abort();
  for (const lasyn::RatingQuestion& q : design.questions) {
    if (q.max <= q.min || q.labels.size() != static_cast<std::size_t>(q.max - q.min + 1))
      std::abort();
    if (design.trapping.enabled && (design.trapping.score < q.min || design.trapping.score > q.max))
      std::abort();
  }
  const nlohmann::ordered_json written = lasyn::study_design_json(design);
  if (lasyn::study_design_json(lasyn::parse_study_design(written.dump(), "again.json")) != written)
    std::abort();
  return 0;
}
