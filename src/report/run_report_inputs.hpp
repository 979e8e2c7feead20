#pragma once

// Reading the files of a finished run for its report, besides the JSON summaries that have
// their own readers in formats/. The report only reads: a required file that is missing, or a
// field that is not what its writer writes, is an Error naming the file (and the line), never a
// crash or a silently empty section.
#include <filesystem>
#include <optional>
#include <string>

namespace lasyn {

// A required text file (an SVG figure), whole.
std::string read_required_text(const std::filesystem::path& path);
// An optional file: nothing when it does not exist.
std::optional<std::string> read_optional_text(const std::filesystem::path& path);

}  // namespace lasyn
