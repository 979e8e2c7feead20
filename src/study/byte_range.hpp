#pragma once

// The Range header of a video request (RFC 9110 section 14): browsers fetch media in pieces,
// and Safari will not play a video whose server ignores them. Only single ranges are
// answered; a list of ranges, or a header that does not parse, gets the whole file, as the RFC
// allows. (lasyn answers ranges itself: Debian's cpp-httplib 0.11.4 announces a wrong
// Content-Length for a range past the end of the file and for lists of ranges.)
#include <cstdint>
#include <string_view>

namespace lasyn {

struct ByteRange {
  enum class Kind { whole, partial, unsatisfiable };
  Kind kind = Kind::whole;
  std::uint64_t first = 0, last = 0;  // inclusive, for a partial answer
};

ByteRange resolve_byte_range(std::string_view header, std::uint64_t size);

}  // namespace lasyn
