#include "synth/observation_layout.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace lasyn {

int ObservationLayout::offset(std::size_t stream) const {
  int sum = 0;
  for (std::size_t s = 0; s < stream; ++s) sum += stream_width(s);
  return sum;
}

int ObservationLayout::width() const { return offset(streams.size()); }

bool frame_present(const ObservationLayout& layout, std::size_t stream,
                   const Eigen::Ref<const Eigen::RowVectorXd>& frame) {
  return !layout.streams[stream].msd || frame(layout.offset(stream)) > -1e9;
}

void validate_layout(const ObservationLayout& layout, const std::string& what) {
  if (layout.streams.empty()) throw Error(what + ": no observation streams");
  if (layout.windows < 1) throw Error(what + ": no windows");
  for (const ObservationStream& s : layout.streams) {
    if (s.static_size < 1) throw Error(what + ": stream " + s.name + " has no values");
    if (s.msd && s.static_size != 1) {
      throw Error(
          fmt::format("{}: MSD stream {} has {} static values (hts_engine's MSD streams have one)",
                      what, s.name, s.static_size));
    }
  }
}

}  // namespace lasyn
