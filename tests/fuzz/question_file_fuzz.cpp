// Question files: whatever parse_question_file accepts, format_question_file must write and
// parse_question_file must read back to the same questions.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "formats/question_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<lasyn::HtsQuestion> questions;
  try {
    questions = lasyn::parse_question_file(text, "fuzz.hed");
  } catch (const lasyn::Error&) {
    return 0;
  }
  const std::string formatted = lasyn::format_question_file(questions);
  if (lasyn::parse_question_file(formatted, "formatted.hed") != questions) std::abort();
  // Matching must terminate on any pattern, against any name in the file.
  for (const auto& question : questions) {
    for (const auto& other : questions) (void)lasyn::hts_question_match(question, other.name);
  }
  return 0;
}
