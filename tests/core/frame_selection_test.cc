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

TEST(FrameSelection, ToleratesSpacesAroundListItems) {
  EXPECT_EQ(ParseFrameSelection("0, 10 ,20", 30), (std::vector<int>{0, 10, 20}));
  EXPECT_THROW(ParseFrameSelection("0,,2", 10), Error);  // an empty item is not a frame
}

TEST(SelectFrameNumbers, SelectsByNumberNotPosition) {
  const std::vector<int> available = {800, 801, 802, 803, 805, 810};
  EXPECT_EQ(SelectFrameNumbers("", available), available);
  EXPECT_EQ(SelectFrameNumbers("800:803", available), (std::vector<int>{800, 801, 802}));
  EXPECT_EQ(SelectFrameNumbers("800::5", available), (std::vector<int>{800, 805, 810}));
  EXPECT_EQ(SelectFrameNumbers("802:", available), (std::vector<int>{802, 803, 805, 810}));
  EXPECT_EQ(SelectFrameNumbers("810,800", available), (std::vector<int>{810, 800}));
}

TEST(SelectFrameNumbers, ListsMixNumbersAndRanges) {
  const std::vector<int> available = {800, 801, 802, 803, 805, 810};
  EXPECT_EQ(SelectFrameNumbers("800:802,805:", available), (std::vector<int>{800, 801, 805, 810}));
  EXPECT_EQ(SelectFrameNumbers("810,800:803:2", available), (std::vector<int>{810, 800, 802}));
  try {
    SelectFrameNumbers("800:802,806:809", available);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "--frames '800:802,806:809': 806:809 selects no frame (the frame numbers are "
              "800..810, 6 frames)");
  }
  EXPECT_THROW(SelectFrameNumbers("800:802,", available), Error);  // an empty item
  EXPECT_THROW(SelectFrameNumbers("800:802,804", available), Error);
}

TEST(SelectFrameNumbers, ErrorsShowTheValidNumbers) {
  const std::vector<int> available = {800, 801, 802};
  try {
    SelectFrameNumbers("0:20", available);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "--frames '0:20': selects no frame (the frame numbers are 800..802, 3 frames)");
  }
  EXPECT_THROW(SelectFrameNumbers("804", available), Error);
  EXPECT_THROW(SelectFrameNumbers("802:800", available), Error);
  EXPECT_THROW(SelectFrameNumbers("800:802:0", available), Error);
  EXPECT_THROW(SelectFrameNumbers("a:b", available), Error);
  EXPECT_THROW(SelectFrameNumbers("1:2:3:4", available), Error);
}

TEST(SelectFramePositions, FindsTheSelectedNumbersInTheList) {
  const std::vector<int> available = {800, 801, 802, 810};
  EXPECT_EQ(SelectFramePositions("801:803", available), (std::vector<int>{1, 2}));
  EXPECT_EQ(SelectFramePositions("810,800", available), (std::vector<int>{3, 0}));
  EXPECT_EQ(SelectFramePositions("", available), (std::vector<int>{0, 1, 2, 3}));
  try {
    SelectFramePositions("1:3", available);  // positions are not numbers
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "--frames '1:3': selects no frame (the frame numbers are 800..810, 4 frames)");
  }
}

TEST(Shard, ParsesIOverN) {
  EXPECT_EQ(ParseShard("").index, 0);
  EXPECT_EQ(ParseShard("").count, 1);
  const Shard shard = ParseShard("3/8");
  EXPECT_EQ(shard.index, 3);
  EXPECT_EQ(shard.count, 8);
}

TEST(Shard, RejectsMalformedSpecsNamingTheFlag) {
  for (const char* spec : {"2/2", "3/2", "-1/2", "0/0", "1", "1/", "/2", "a/b", "1/2/3", "1/2x"}) {
    try {
      ParseShard(spec);
      ADD_FAILURE() << spec << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()),
                std::string("--shard: expected i/n with 0 <= i < n, found '") + spec + "'");
    }
  }
}

TEST(Shard, ChunksAreContiguousAndJoinToTheList) {
  const std::vector<int> frames = {10, 11, 12, 13, 14};
  // size * i / n: 5 * 0 / 2 = 0, 5 * 1 / 2 = 2, 5 * 2 / 2 = 5.
  EXPECT_EQ(ShardFrames(frames, ParseShard("0/2")), (std::vector<int>{10, 11}));
  EXPECT_EQ(ShardFrames(frames, ParseShard("1/2")), (std::vector<int>{12, 13, 14}));
  // Thirds of 5: bounds 0, 1, 3, 5.
  EXPECT_EQ(ShardFrames(frames, ParseShard("0/3")), (std::vector<int>{10}));
  EXPECT_EQ(ShardFrames(frames, ParseShard("1/3")), (std::vector<int>{11, 12}));
  EXPECT_EQ(ShardFrames(frames, ParseShard("2/3")), (std::vector<int>{13, 14}));
  // More shards than frames: some are empty.
  EXPECT_EQ(ShardFrames({7, 8}, ParseShard("0/4")), std::vector<int>{});
  EXPECT_EQ(ShardFrames({7, 8}, ParseShard("1/4")), std::vector<int>{7});
  EXPECT_EQ(ShardFrames(frames, Shard()), frames);
}

}  // namespace
}  // namespace deepcap
