// CSV tables: whatever parses must write back, field by field through csv_line, to text that
// parses to the same table.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/csv_field.hpp"
#include "core/csv_table.hpp"
#include "core/error.hpp"

namespace {

std::string written(const lasyn::CsvTable& table) {
  std::string text = lasyn::csv_line(table.columns());
  for (std::size_t row = 0; row < table.rows(); ++row) {
    std::vector<std::string> fields;
    for (std::size_t c = 0; c < table.columns().size(); ++c) fields.push_back(table.at(row, c));
    text += lasyn::csv_line(fields);
  }
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const lasyn::CsvTable table(text, "fuzz.csv");
    // A blank line in a one-column table reads as nothing, so only wider tables round-trip
    // every record.
    if (table.columns().size() < 2) return 0;
    const std::string again = written(table);
    if (written(lasyn::CsvTable(again, "again.csv")) != again) std::abort();
  } catch (const lasyn::Error&) {
  }
  return 0;
}
