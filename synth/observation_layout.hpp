#pragma once

// How the frames of an HTS observation file (.cmp) divide into streams. Each stream holds its
// static values, then their deltas, then their delta-deltas (HTS windows, dynamic_features.hpp),
// and the streams follow one another in the frame. An MSD stream (log F0) is absent in some
// frames: there its static value is HTS's LZERO, -1e10, and the frame belongs to the stream's
// zero-dimensional (unvoiced) space.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace lasyn {

inline constexpr double kUnvoicedValue = -1e10;  // HTS LZERO

struct ObservationStream {
  std::string name;     // as the .htsvoice STREAM_TYPE: "MCP", "LF0", "FACE", "HEAD", ...
  int static_size = 0;  // values per frame before the dynamic features
  bool msd = false;
};

struct ObservationLayout {
  std::vector<ObservationStream> streams;
  int windows = 3;  // static, delta, delta-delta

  int stream_width(std::size_t stream) const { return streams[stream].static_size * windows; }
  int offset(std::size_t stream) const;  // first column of the stream in a frame
  int width() const;                     // values per frame
};

// Whether frame `row` is present in the stream (always, unless it is an MSD stream whose
// static value marks the frame unvoiced: anything at or below -1e9 counts as LZERO).
bool frame_present(const ObservationLayout& layout, std::size_t stream,
                   const Eigen::Ref<const Eigen::RowVectorXd>& frame);

// Throws Error naming `what` for an empty layout, a stream without values, or an MSD stream
// with more than one static value (hts_engine's MSD streams are scalar).
void validate_layout(const ObservationLayout& layout, const std::string& what);

}  // namespace lasyn
