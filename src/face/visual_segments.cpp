#include "face/visual_segments.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace lasyn {
namespace {

std::vector<ClassSegment> runs(const std::vector<int>& classes) {
  std::vector<ClassSegment> segments;
  for (int i = 0; i < static_cast<int>(classes.size()); ++i) {
    if (segments.empty() || segments.back().visual_class != classes[i]) {
      segments.push_back({i, i, classes[i]});
    }
    segments.back().end = i + 1;
  }
  return segments;
}

// Index of the shortest segment below min_frames, or -1.
int shortest_short(const std::vector<ClassSegment>& segments, int min_frames) {
  int found = -1;
  for (int i = 0; i < static_cast<int>(segments.size()); ++i) {
    if (segments[i].frames() >= min_frames) continue;
    if (found < 0 || segments[i].frames() < segments[found].frames()) found = i;
  }
  return found;
}

double posterior_sum(const Eigen::MatrixXd& posteriors, const ClassSegment& s, int visual_class) {
  return posteriors.block(s.begin, visual_class, s.frames(), 1).sum();
}

// The class segment `i` takes when it is absorbed.
int absorbing_class(const std::vector<ClassSegment>& segments, int i,
                    const Eigen::MatrixXd& posteriors) {
  const bool has_left = i > 0, has_right = i + 1 < static_cast<int>(segments.size());
  if (!has_right) return segments[i - 1].visual_class;
  if (!has_left) return segments[i + 1].visual_class;
  const int left = segments[i - 1].visual_class, right = segments[i + 1].visual_class;
  return posterior_sum(posteriors, segments[i], right) >
                 posterior_sum(posteriors, segments[i], left)
             ? right
             : left;
}

void merge_equal_neighbours(std::vector<ClassSegment>& segments) {
  std::vector<ClassSegment> merged;
  for (const ClassSegment& s : segments) {
    if (!merged.empty() && merged.back().visual_class == s.visual_class) {
      merged.back().end = s.end;
    } else {
      merged.push_back(s);
    }
  }
  segments = std::move(merged);
}

}  // namespace

std::vector<ClassSegment> class_segments(const std::vector<int>& classes,
                                         const Eigen::MatrixXd& posteriors, int min_frames) {
  std::vector<ClassSegment> segments = runs(classes);
  while (segments.size() > 1) {
    const int i = shortest_short(segments, min_frames);
    if (i < 0) break;
    segments[i].visual_class = absorbing_class(segments, i, posteriors);
    merge_equal_neighbours(segments);
  }
  return segments;
}

std::vector<Label> segment_labels(const std::vector<ClassSegment>& segments, double frame_rate) {
  std::vector<Label> labels;
  for (const ClassSegment& s : segments) {
    labels.push_back({to_htk_units(s.begin / frame_rate), to_htk_units(s.end / frame_rate),
                      std::string(kVisualClassNames[s.visual_class]), std::nullopt});
  }
  return labels;
}

int visual_class_index(const Label& label, const std::string& file) {
  const auto name = std::find(kVisualClassNames.begin(), kVisualClassNames.end(), label.name);
  if (name == kVisualClassNames.end()) {
    throw Error(file, "visual class \"" + label.name + "\" is not N, B or L");
  }
  return static_cast<int>(name - kVisualClassNames.begin());
}

std::vector<int> frame_classes(const std::vector<Label>& labels, int frames, double frame_rate,
                               const std::string& file) {
  std::vector<int> classes(frames, -1);
  for (const Label& label : labels) {
    const int visual_class = visual_class_index(label, file);
    // Frames whose centre (i + 0.5) / rate lies in [start, end).
    const auto frame_at = [&](std::int64_t t) {
      return static_cast<int>(std::clamp(std::ceil(to_seconds(t) * frame_rate - 0.5), 0.0,
                                         static_cast<double>(frames)));
    };
    std::fill(classes.begin() + frame_at(label.start), classes.begin() + frame_at(label.end),
              visual_class);
  }
  return classes;
}

}  // namespace lasyn
