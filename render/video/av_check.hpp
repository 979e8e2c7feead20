#pragma once

// Internal to lasyn_video: libav* calls report failure as a negative AVERROR code; these turn
// one into a lasyn::Error naming the file being written, what failed and av_strerror's text.
#include <filesystem>
#include <string>

namespace lasyn::video_detail {

// av_strerror's text for an AVERROR code, e.g. "No such file or directory".
std::string av_error_text(int code);

// Throws Error "FILE: WHAT: TEXT" when code < 0; returns code otherwise.
int av_check(int code, const std::filesystem::path& file, const std::string& what);

// libav logs nothing short of fatal from then on: x264 prints statistics when it closes, the
// demuxer complains about broken files that lasyn reports itself, and the command line has its
// own progress lines.
void quiet_libav();

}  // namespace lasyn::video_detail
