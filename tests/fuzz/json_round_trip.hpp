#pragma once

// The body of the fuzz targets of lasyn's JSON summaries: whatever parses must write back to
// JSON that parses to the same values, and so writes the same JSON again, since the run report
// reads what the stages wrote.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace lasyn {

template <typename Parse, typename Write>
int json_round_trip(const std::uint8_t* data, std::size_t size, const char* file, Parse parse,
                    Write write) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string written;
  try {
    written = write(parse(text, file)).dump();
  } catch (const Error&) {
    return 0;
  }
  if (write(parse(written, file)).dump() != written) std::abort();
  return 0;
}

}  // namespace lasyn
