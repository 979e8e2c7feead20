// The demo corpus's laugh at its apex, through the marker rig onto the default head: it must
// read as a laugh, not as an "oh". The upper teeth show below the upper lip, the mouth is wider
// and its corners rise above the upper lip's edge, and the lower lids rise (the eyes narrow);
// seen from the front, the corners stand above the opening and the lower lip does not hang.
// Measured on the deformed mesh itself, at the apex levels of face_actions.hpp: the held smile
// strengthened by laughter (1.15), the upper lip lifted off the teeth with it, the jaw at a full
// laughing opening and the squeeze half on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>
#include <vector>

#include "corpus/demo/face_actions.hpp"
#include "render/avatar/procedural_head.hpp"
#include "render/rig/face_rig.hpp"

namespace lasyn {
namespace {

struct Apex {
  AvatarMesh head = build_procedural_head({}, 1, "scene");
  std::vector<Eigen::Vector3f> rest = head.positions, apex;

  Apex() {
    ActionLevels levels;
    levels.smile = levels.lip_raise = 1.15;
    levels.jaw = 1.0;
    levels.squeeze = 0.5;
    Eigen::VectorXd face = neutral_template();
    apply_actions(typical_face_actions(), levels, face);
    RigFrame frame;
    frame.marker_offsets = Eigen::Map<const Eigen::Matrix3Xd>(
        Eigen::VectorXd(face - neutral_template()).data(), 3, kMarkerCount);
    FaceRig(head).deform(frame, apex);
  }

  // The vertices of triangles of `material` on `part`, with |x| below `half_width`.
  std::vector<int> vertices(Material material, RigPart part, double half_width) const {
    std::vector<int> found;
    for (std::size_t t = 0; t < head.triangle_count(); ++t) {
      if (head.materials[t] != material) continue;
      for (int k = 0; k < 3; ++k) {
        const int v = head.triangles[t][k];
        if (head.parts[v] == part && std::abs(head.positions[v].x()) < half_width)
          found.push_back(v);
      }
    }
    std::sort(found.begin(), found.end());
    found.erase(std::unique(found.begin(), found.end()), found.end());
    return found;
  }
};

double lowest(const std::vector<int>& vertices, const std::vector<Eigen::Vector3f>& positions) {
  double y = std::numeric_limits<double>::infinity();
  for (int v : vertices) y = std::min(y, static_cast<double>(positions[v].y()));
  return y;
}

double highest(const std::vector<int>& vertices, const std::vector<Eigen::Vector3f>& positions) {
  double y = -std::numeric_limits<double>::infinity();
  for (int v : vertices) y = std::max(y, static_cast<double>(positions[v].y()));
  return y;
}

// The midline vertices of the upper lip (those the laugh lifts) or of the lower lip (those
// the jaw takes down).
std::vector<int> lip(const Apex& a, bool upper) {
  std::vector<int> found;
  for (int v : a.vertices(Material::Lips, RigPart::Face, 0.3)) {
    if ((a.apex[v].y() > a.rest[v].y()) == upper) found.push_back(v);
  }
  return found;
}

// How much of the upper incisors' height shows between the lips, seen from the front: from
// the upper lip's edge down to the incisal edge or the lower lip, whichever is higher.
double teeth_shown(const Apex& a, const std::vector<Eigen::Vector3f>& positions) {
  // The teeth are rigid with the skull: their edge is where it was.
  const double edge = lowest(a.vertices(Material::Teeth, RigPart::Skull, 0.4), a.rest);
  const double lower_lip = highest(lip(a, false), positions);
  return std::max(0.0, lowest(lip(a, true), positions) - std::max(edge, lower_lip));
}

TEST(LaughApex, TheUpperTeethShowBetweenTheLips) {
  const Apex a;
  const double rest = teeth_shown(a, a.rest), apex = teeth_shown(a, a.apex);
  std::printf("[ figures  ] upper incisors shown: %.2f cm at rest, %.2f at apex\n", rest, apex);
  // A relaxed mouth's lips part by a millimetre or two; a laugh bares most of the crown.
  EXPECT_LT(rest, 0.2);
  EXPECT_GT(apex, 0.6);
}

TEST(LaughApex, TheMouthWidensAndItsCornersRiseAboveTheLipsEdge) {
  const Apex a;
  const auto at = [&](const std::vector<Eigen::Vector3f>& p, const char* name) {
    return p[a.head.marker_vertices[*marker_index(name)]];
  };
  const double width_rest = (at(a.rest, "MOUTH_CORNER_L") - at(a.rest, "MOUTH_CORNER_R")).norm();
  const double width_apex = (at(a.apex, "MOUTH_CORNER_L") - at(a.apex, "MOUTH_CORNER_R")).norm();
  const std::vector<int> upper = lip(a, true);
  const double above_rest = at(a.rest, "MOUTH_CORNER_L").y() - lowest(upper, a.rest);
  const double above_apex = at(a.apex, "MOUTH_CORNER_L").y() - lowest(upper, a.apex);
  std::printf(
      "[ figures  ] mouth %.0f %% wider; corners %.2f cm above the upper lip's edge at rest, "
      "%.2f at apex\n",
      100 * (width_apex / width_rest - 1), above_rest, above_apex);
  EXPECT_GT(width_apex / width_rest, 1.2);
  EXPECT_GT(above_apex, above_rest + 0.1);
}

// The mouth as the camera sees it, orthographically from the front: a raster over the mouth
// whose cells say what surface is frontmost there, skin, lips or the inside of the mouth
// (teeth, gums, tongue, the cavity's wall); the picture shows these shapes.
class FrontView {
 public:
  enum Cell : char { Skin, Lips, Inside };

  FrontView(const AvatarMesh& head, const std::vector<Eigen::Vector3f>& positions) {
    std::vector<float> depth(kColumns * kRows, -std::numeric_limits<float>::infinity());
    for (std::size_t t = 0; t < head.triangle_count(); ++t) {
      const Material m = head.materials[t];
      const Cell cell = m == Material::Lips ? Lips : is_mouth_material(m) ? Inside : Skin;
      raster(positions, head.triangles[t], [&](int at, float z) {
        if (z > depth[at]) depth[at] = z, cells_[at] = cell;
      });
    }
  }

  // The outline of what is at least `lowest` (Lips: the lips and the opening; Inside: the
  // opening), per column: the top and bottom, NaN where the column has none.
  struct Outline {
    std::vector<double> top = std::vector<double>(kColumns, std::nan("")),
                        bottom = std::vector<double>(kColumns, std::nan(""));

    // How far it reaches on the subject's left (side +1) or right (-1), cm.
    double reach(int side) const {
      double reach = 0;
      for (int c = 0; c < kColumns; ++c) {
        if (!std::isnan(top[c])) reach = std::max(reach, column_x(c) * side);
      }
      return reach;
    }
    // The mean of `edge` over the columns from `from` to `to` (cm of x, from < to).
    static double mean(const std::vector<double>& edge, double from, double to) {
      double sum = 0;
      int count = 0;
      for (int c = 0; c < kColumns; ++c) {
        if (column_x(c) < from || column_x(c) > to || std::isnan(edge[c])) continue;
        sum += edge[c], ++count;
      }
      return count > 0 ? sum / count : std::nan("");
    }
    double top_at(double from, double to) const { return mean(top, from, to); }
    double bottom_at(double from, double to) const { return mean(bottom, from, to); }
    // The mid-height of its outermost tenth on one side: where its corner points.
    double corner(int side) const {
      const double w = reach(side);
      const double from = side > 0 ? 0.9 * w : -w, to = side > 0 ? w : -0.9 * w;
      return 0.5 * (top_at(from, to) + bottom_at(from, to));
    }
  };

  Outline outline(Cell lowest) const {
    Outline o;
    for (int c = 0; c < kColumns; ++c) {
      for (int r = 0; r < kRows; ++r) {
        if (cells_[r * kColumns + c] < lowest) continue;
        if (std::isnan(o.bottom[c])) o.bottom[c] = row_y(r);
        o.top[c] = row_y(r);
      }
    }
    return o;
  }

 private:
  static constexpr double kCell = 0.02, kLeft = -4.0, kLow = -9.5;  // cm
  static constexpr int kColumns = 400, kRows = 300;

  static double column_x(int c) { return kLeft + (c + 0.5) * kCell; }
  static double row_y(int r) { return kLow + (r + 0.5) * kCell; }

  // Calls visit(cell, z) for every raster cell whose centre the triangle covers.
  template <typename Visit>
  static void raster(const std::vector<Eigen::Vector3f>& p, const Eigen::Vector3i& t,
                     Visit&& visit) {
    const Eigen::Vector3f &a = p[t[0]], &b = p[t[1]], &c = p[t[2]];
    const float area = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (area == 0) return;
    const auto span = [](float low, float high, double origin, int count) {
      return std::pair(
          std::max(0, static_cast<int>(std::ceil((low - origin) / kCell - 0.5))),
          std::min(count - 1, static_cast<int>(std::floor((high - origin) / kCell - 0.5))));
    };
    const auto [c0, c1] =
        span(std::min({a.x(), b.x(), c.x()}), std::max({a.x(), b.x(), c.x()}), kLeft, kColumns);
    const auto [r0, r1] =
        span(std::min({a.y(), b.y(), c.y()}), std::max({a.y(), b.y(), c.y()}), kLow, kRows);
    for (int r = r0; r <= r1; ++r) {
      for (int col = c0; col <= c1; ++col) {
        const float x = static_cast<float>(column_x(col)), y = static_cast<float>(row_y(r));
        const float wa = ((b.x() - x) * (c.y() - y) - (c.x() - x) * (b.y() - y)) / area;
        const float wb = ((c.x() - x) * (a.y() - y) - (a.x() - x) * (c.y() - y)) / area;
        const float wc = 1 - wa - wb;
        if (wa >= 0 && wb >= 0 && wc >= 0)
          visit(r * kColumns + col, wa * a.z() + wb * b.z() + wc * c.z());
      }
    }
  }

  std::vector<Cell> cells_ = std::vector<Cell>(kColumns * kRows, Skin);
};

// Seen from the front at the apex, the mouth must be a laugh's, not an "oh": its corners, where
// the red ends, above the opening's top edge at the centre (an "oh" has them halfway down an
// oval), and the lower lip's red not stretched into a hanging band below the opening.
TEST(LaughApex, SeenFromTheFrontTheCornersLeadAndTheLowerLipDoesNotHang) {
  const Apex a;
  struct Mouth {
    double corners_above_opening, lower_red, opening;
  };
  const auto measure = [&](const std::vector<Eigen::Vector3f>& positions) {
    const FrontView view(a.head, positions);
    const FrontView::Outline red = view.outline(FrontView::Lips);
    const FrontView::Outline opening = view.outline(FrontView::Inside);
    const double top = opening.top_at(-0.2, 0.2), bottom = opening.bottom_at(-0.2, 0.2);
    return Mouth{0.5 * (red.corner(1) + red.corner(-1)) - top, bottom - red.bottom_at(-0.2, 0.2),
                 top - bottom};
  };
  const Mouth rest = measure(a.rest), apex = measure(a.apex);
  std::printf(
      "[ figures  ] corners %.2f cm above the opening's top at rest, %.2f at apex; lower lip's "
      "red %.2f cm high at rest, %.2f at apex; opening %.2f cm high at apex\n",
      rest.corners_above_opening, apex.corners_above_opening, rest.lower_red, apex.lower_red,
      apex.opening);
  EXPECT_GT(apex.corners_above_opening, 0.05);
  EXPECT_LT(apex.lower_red, 1.8);
}

// The lower lid: the skin the closed-eye pose moves, below the eye's centre.
TEST(LaughApex, TheLowerLidsRise) {
  const Apex a;
  ASSERT_EQ(a.head.blink_left.size(), a.head.vertex_count());
  double centre = 0;
  int moved = 0;
  for (std::size_t v = 0; v < a.head.vertex_count(); ++v) {
    if (a.head.parts[v] == RigPart::EyeLeft) centre += a.rest[v].y(), ++moved;
  }
  ASSERT_GT(moved, 0);
  centre /= moved;
  double rise = 0;
  int lid = 0;
  for (std::size_t v = 0; v < a.head.vertex_count(); ++v) {
    if (a.head.parts[v] != RigPart::Face || a.rest[v].y() >= centre) continue;
    if ((a.head.blink_left[v] - a.rest[v]).norm() < 0.05f) continue;
    rise += a.apex[v].y() - a.rest[v].y(), ++lid;
  }
  ASSERT_GT(lid, 0);
  std::printf("[ figures  ] left lower lid: %d vertices rise %.2f cm on average\n", lid,
              rise / lid);
  EXPECT_GT(rise / lid, 0.15);
}

}  // namespace
}  // namespace lasyn
