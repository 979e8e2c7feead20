#include "render/video/av_check.hpp"

#include <fmt/format.h>

extern "C" {
#include <libavutil/error.h>
#include <libavutil/log.h>
}

#include <mutex>

#include "core/error.hpp"

namespace lasyn::video_detail {

std::string av_error_text(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  if (av_strerror(code, text, sizeof text) < 0) return fmt::format("error code {}", code);
  return text;
}

int av_check(int code, const std::filesystem::path& file, const std::string& what) {
  if (code < 0) throw Error(file.string(), what + ": " + av_error_text(code));
  return code;
}

void quiet_libav() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_level(AV_LOG_FATAL); });
}

}  // namespace lasyn::video_detail
