#include "core/markup_escape.hpp"

#include <gtest/gtest.h>

namespace lasyn {
namespace {

TEST(MarkupEscape, ReplacesTheFiveSpecialCharacters) {
  EXPECT_EQ(markup_escape(R"(a < b && "c" > 'd')"),
            "a &lt; b &amp;&amp; &quot;c&quot; &gt; &#39;d&#39;");
  EXPECT_EQ(markup_escape("&amp;"), "&amp;amp;");  // escaping is not idempotent, by design
}

TEST(MarkupEscape, KeepsTextAndWhitespaceButNotOtherControlCharacters) {
  EXPECT_EQ(markup_escape("C1\tsynthesized\nmotion"), "C1\tsynthesized\nmotion");
  EXPECT_EQ(markup_escape(std::string("a\0b\x1f"
                                      "c\r",
                                      6)),
            "a b c ");
  EXPECT_EQ(markup_escape("caf\xc3\xa9"), "caf\xc3\xa9");  // UTF-8 passes through
  EXPECT_EQ(markup_escape(""), "");
}

}  // namespace
}  // namespace lasyn
