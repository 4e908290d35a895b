#include "core/frame_selection.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace deepcap {
namespace {

TEST(FrameSelection, ListsRangesAndAll) {
  EXPECT_EQ(ParseFrameSelection("", 3), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(ParseFrameSelection("0,10,20", 30), (std::vector<int>{0, 10, 20}));
  EXPECT_EQ(ParseFrameSelection("2:8:3", 30), (std::vector<int>{2, 5}));
  EXPECT_EQ(ParseFrameSelection("5:", 7), (std::vector<int>{5, 6}));
  EXPECT_EQ(ParseFrameSelection(":2", 7), (std::vector<int>{0, 1}));
}

TEST(FrameSelection, RejectsBadSpecs) {
  EXPECT_THROW(ParseFrameSelection("0,x", 10), Error);
  EXPECT_THROW(ParseFrameSelection("0:20", 10), Error);
  EXPECT_THROW(ParseFrameSelection("5:5", 10), Error);
  EXPECT_THROW(ParseFrameSelection("0:5:0", 10), Error);
  EXPECT_THROW(ParseFrameSelection("12", 10), Error);
  EXPECT_THROW(ParseFrameSelection("-1", 10), Error);
}

}  // namespace
}  // namespace deepcap
