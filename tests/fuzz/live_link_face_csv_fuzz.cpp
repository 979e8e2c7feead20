// Live Link Face CSV: whatever parses must write back and read to the same frames, and each
// timecode must print as text that reads back to it.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "formats/live_link_face_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lasyn::LiveLinkFaceRecording recording;
  try {
    recording = lasyn::parse_live_link_face_csv(text, "fuzz.csv");
  } catch (const lasyn::Error&) {
    return 0;
  }
  const std::string written = lasyn::format_live_link_face_csv(recording.frames, {30000, 1001});
  const auto again = lasyn::parse_live_link_face_csv(written, "written.csv");
  if (again.frames != recording.frames) std::abort();
  for (std::size_t i = 0; i < again.timecodes.size(); ++i) {
    if (again.timecodes[i] !=
        lasyn::live_link_timecode(static_cast<std::int64_t>(i), {30000, 1001}))
      std::abort();
  }
  // The first timecode, printed in place of the written one, reads back as it was.
  const std::size_t row = written.find('\n') + 1;
  const std::string retimed = written.substr(0, row) +
                              lasyn::format_live_link_timecode(recording.timecodes[0]) +
                              written.substr(written.find(',', row));
  if (lasyn::parse_live_link_face_csv(retimed, "retimed.csv").timecodes[0] !=
      recording.timecodes[0])
    std::abort();
  return 0;
}
