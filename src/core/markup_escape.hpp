#pragma once

// Text made safe inside XML and HTML, as element content or a quoted attribute value: & < > " '
// become character references (&#39; for the apostrophe, which both languages know), and the
// control characters XML 1.0 forbids even as references become spaces (tab and newline stay).
#include <string>
#include <string_view>

namespace lasyn {

std::string markup_escape(std::string_view text);

}  // namespace lasyn
