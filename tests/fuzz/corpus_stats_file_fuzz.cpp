// The corpus statistics: whatever parses must write back to JSON that parses to the same values,
// and so writes the same JSON again, since the run report reads what the stages wrote.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "formats/corpus_stats_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lasyn::CorpusStatsSummary parsed;
  try {
    parsed = lasyn::parse_corpus_stats(text, "corpus-stats.json");
  } catch (const lasyn::Error&) {
    return 0;
  }
  const std::string written = lasyn::corpus_stats_json(parsed).dump();
  if (lasyn::corpus_stats_json(lasyn::parse_corpus_stats(written, "corpus-stats.json")).dump() !=
      written)
    std::abort();
  return 0;
}
