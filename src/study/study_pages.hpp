#pragma once

// The participant's page (src/study/pages: index.html, app.js, app.css), compiled into the
// binary by src/study/embed_pages.cmake so that the one lasyn executable is the whole server.
#include <string_view>
#include <vector>

namespace lasyn {

struct StudyPage {
  std::string_view path;          // "/app.js"; the HTML is "/"
  std::string_view content_type;  // with its charset
  std::string_view body;
};

const std::vector<StudyPage>& study_pages();

}  // namespace lasyn
