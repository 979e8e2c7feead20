#include "analysis/figure5_chart.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/markup_escape.hpp"

namespace lasyn {

namespace {

constexpr int kWidth = 800, kHeight = 420;
constexpr int kLeft = 110, kRight = 210, kTop = 56, kBottom = 48;
constexpr const char* kColours[] = {"#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b3"};

struct Frame {
  double low = 0, high = 4;
  double y(double score) const {
    return kTop + (high - score) / (high - low) * (kHeight - kTop - kBottom);
  }
};

std::string axis(const StudyAnalysis& a, const Frame& f) {
  const RatingQuestion& q = a.questions.front();
  std::string svg = fmt::format(R"(<line x1="{0}" y1="{1}" x2="{0}" y2="{2}" stroke="#333"/>)"
                                R"(<line x1="{0}" y1="{2}" x2="{3}" y2="{2}" stroke="#333"/>)",
                                kLeft, kTop, kHeight - kBottom, kWidth - kRight);
  for (int v = q.min; v <= q.max; ++v) {
    const std::size_t i = std::size_t(v - q.min);
    const std::string label =
        fmt::format("{} {}", v, i < q.labels.size() ? q.labels[i] : std::string());
    svg += fmt::format(R"(<line x1="{0}" y1="{1:.1f}" x2="{2}" y2="{1:.1f}" stroke="#ddd"/>)"
                       R"(<text x="{3}" y="{4:.1f}" text-anchor="end" font-size="12">{5}</text>)",
                       kLeft, f.y(v), kWidth - kRight, kLeft - 6, f.y(v) + 4, markup_escape(label));
  }
  return svg;
}

std::string bars(const StudyAnalysis& a, const Frame& f) {
  const double group = double(kWidth - kLeft - kRight) / double(a.conditions.size());
  const double bar = group * 0.8 / double(a.questions.size());
  std::string svg;
  for (std::size_t c = 0; c < a.conditions.size(); ++c) {
    const double x0 = kLeft + group * double(c) + group * 0.1;
    for (std::size_t q = 0; q < a.questions.size(); ++q) {
      const ScoreSummary& s = a.means[q][c];
      const double x = x0 + bar * double(q), width = bar * 0.92, mid = x + width / 2;
      svg += fmt::format(R"(<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" fill="{}">)"
                         R"(<title>{} {}: {:.2f} ± {:.2f} (n = {})</title></rect>)",
                         x, f.y(s.mean), width, f.y(f.low) - f.y(s.mean), kColours[q % 5],
                         markup_escape(a.conditions[c]), markup_escape(a.questions[q].id), s.mean,
                         s.se, s.n);
      svg += fmt::format(
          R"(<path d="M{0:.1f} {1:.1f}V{2:.1f}M{3:.1f} {1:.1f}H{4:.1f}M{3:.1f} {2:.1f}H{4:.1f}")"
          R"( stroke="#222" fill="none"/>)",
          mid, f.y(std::min(f.high, s.mean + s.se)), f.y(std::max(f.low, s.mean - s.se)),
          mid - width / 5, mid + width / 5);
    }
    svg += fmt::format(R"(<text x="{:.1f}" y="{}" text-anchor="middle" font-size="13">{}</text>)",
                       x0 + group * 0.4, kHeight - kBottom + 20, markup_escape(a.conditions[c]));
  }
  return svg;
}

std::string legend(const StudyAnalysis& a) {
  std::string svg;
  for (std::size_t q = 0; q < a.questions.size(); ++q) {
    const int y = kTop + 10 + 22 * int(q);
    svg += fmt::format(R"(<rect x="{}" y="{}" width="14" height="14" fill="{}"/>)"
                       R"(<text x="{}" y="{}" font-size="12">{} {}</text>)",
                       kWidth - kRight + 14, y, kColours[q % 5], kWidth - kRight + 34, y + 11,
                       markup_escape(a.questions[q].id), markup_escape(a.questions[q].text));
  }
  return svg;
}

}  // namespace

std::string figure5_svg(const StudyAnalysis& a, const std::string& note) {
  const Frame frame{double(a.questions.front().min), double(a.questions.front().max)};
  std::string svg = fmt::format(
      R"(<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{1}" viewBox="0 0 {0} {1}")"
      R"( font-family="DejaVu Sans, sans-serif" role="img">)"
      R"(<rect width="{0}" height="{1}" fill="#fff"/>)"
      R"(<text x="{2}" y="24" text-anchor="middle" font-size="15">Mean scores per condition)"
      R"( and question (± standard error)</text>)",
      kWidth, kHeight, kWidth / 2);
  if (!note.empty())
    svg += fmt::format(
        R"(<text x="{}" y="42" text-anchor="middle" font-size="12" fill="#b00">{}</text>)",
        kWidth / 2, markup_escape(note));
  svg += axis(a, frame) + bars(a, frame) + legend(a);
  return svg + "</svg>\n";
}

}  // namespace lasyn
