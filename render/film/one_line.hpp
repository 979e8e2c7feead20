#pragma once

// Internal to lasyn_film: OpenImageIO's and OpenEXR's messages may span lines; lasyn's errors
// are one line.
#include <algorithm>
#include <string>

namespace lasyn::film_detail {

inline std::string one_line(std::string message) {
  std::replace(message.begin(), message.end(), '\n', ' ');
  while (!message.empty() && message.back() == ' ') message.pop_back();
  return message.empty() ? "the library gave no message" : message;
}

}  // namespace lasyn::film_detail
