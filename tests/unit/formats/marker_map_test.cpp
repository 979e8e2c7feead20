#include "formats/marker_map.hpp"

#include <gtest/gtest.h>

#include "tests/support/error_text.hpp"

namespace lasyn {
namespace {
using testing_support::error_of;

// A five-marker template stands in for lasyn's 33: the parser takes the names it is given.
const std::vector<std::string_view> kTemplate{"CHIN", "BROW_L", "BROW_R", "LIP_U", "LIP_D"};

MarkerMap parse(const std::string& text) { return parse_marker_map(text, "map.json", kTemplate); }

// Four of the five template names are given: a corpus need not have every template marker.
TEST(MarkerMap, ReadsEveryRoleSortedByFileName) {
  const MarkerMap map = parse(R"({"format": "lasyn-marker-map", "markers": {
      "Face:Chin": "CHIN", "Face:LBrow": "BROW_L", "Face:RBrow": "BROW_R", "Face:Lip": "LIP_U",
      "HeadRig:Top": "rigid", "Body:Chest": "drop", "Face:Extra1": "keep"}})");
  ASSERT_EQ(map.markers.size(), 7u);
  EXPECT_EQ(map.markers[0].file_name, "Body:Chest");
  EXPECT_EQ(map.markers[0].role, MarkerRole::Drop);
  EXPECT_EQ(map.markers[1].file_name, "Face:Chin");
  EXPECT_EQ(map.markers[1].role, MarkerRole::Template);
  EXPECT_EQ(map.markers[1].template_index, 0);
  EXPECT_EQ(map.markers[2].role, MarkerRole::Keep);
  EXPECT_EQ(map.markers[3].template_index, 1);
  EXPECT_EQ(map.markers[4].template_index, 3);
  EXPECT_EQ(map.markers[6].file_name, "HeadRig:Top");
  EXPECT_EQ(map.markers[6].role, MarkerRole::Rigid);
  const MarkerMap again = parse(format_marker_map(map, kTemplate));
  ASSERT_EQ(again.markers.size(), map.markers.size());
  for (std::size_t i = 0; i < map.markers.size(); ++i) {
    EXPECT_EQ(again.markers[i].file_name, map.markers[i].file_name);
    EXPECT_EQ(again.markers[i].role, map.markers[i].role);
    EXPECT_EQ(again.markers[i].template_index, map.markers[i].template_index);
  }
}

TEST(MarkerMap, ErrorsNameTheFileAndTheField) {
  EXPECT_EQ(error_of([] { parse(R"({"format": "other", "markers": {}})"); }),
            "map.json: /format: must be \"lasyn-marker-map\"");
  EXPECT_EQ(error_of([] {
              parse(R"({"format": "lasyn-marker-map", "markers": {"a": "CHIN", "b": "BROW_L",
                         "c": "BROW_R", "d": "NOSE"}})");
            }),
            "map.json: /markers/d: \"NOSE\" is neither one of the 5 template markers nor rigid, "
            "drop or keep");
  EXPECT_EQ(error_of([] {
              parse(R"({"format": "lasyn-marker-map", "markers": {"a": "CHIN", "b": "BROW_L",
                         "c": "BROW_R", "e": "LIP_U", "d": "CHIN"}})");
            }),
            "map.json: /markers/d: CHIN is already the role of \"a\"");
  EXPECT_EQ(error_of([] {
              parse(R"({"format": "lasyn-marker-map", "markers": {"a": "CHIN", "b": "BROW_L",
                         "c": "BROW_R", "d": "keep"}})");
            }),
            "map.json: /markers: 3 markers map to template names; at least 4 are needed, to place "
            "the head and bind the avatar");
  EXPECT_EQ(error_of([] { parse(R"({"format": "lasyn-marker-map", "markers": {"a": 3}})"); }),
            "map.json: /markers/a: must be a non-empty string");
  EXPECT_EQ(error_of([] { parse(R"({"format": "lasyn-marker-map", "marker": {}})"); }),
            "map.json: /marker: is not a field of a marker map");
  EXPECT_EQ(error_of([] { parse(R"({"format": "lasyn-marker-map", "markers": []})"); }),
            "map.json: /markers: must be an object");
  EXPECT_EQ(error_of([] { parse(R"({"format": "lasyn-marker-map", "markers": {"": "drop"}})"); }),
            "map.json: /markers/: a marker name must not be empty");
}

}  // namespace
}  // namespace lasyn
