#include "video/av_check.hpp"

extern "C" {
#include <libavutil/error.h>
}

#include "core/error.hpp"

namespace lasyn::video_detail {

std::string av_error_text(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  if (av_strerror(code, text, sizeof text) < 0) return "error code " + std::to_string(code);
  return text;
}

int av_check(int code, const std::filesystem::path& file, const std::string& what) {
  if (code < 0) throw Error(file.string(), what + ": " + av_error_text(code));
  return code;
}

}  // namespace lasyn::video_detail
