#include "core/string_list.h"

#include <gtest/gtest.h>

namespace deepcap {
namespace {

using Items = std::vector<std::string>;

TEST(SplitList, SplitsAndTrims) {
  EXPECT_EQ(SplitList("cam00,cam03"), (Items{"cam00", "cam03"}));
  EXPECT_EQ(SplitList(" a ,\tb\t, c"), (Items{"a", "b", "c"}));
  EXPECT_EQ(SplitList("one"), (Items{"one"}));
  EXPECT_EQ(SplitList("a b,c"), (Items{"a b", "c"}));  // inner spaces stay
  EXPECT_EQ(SplitList("0:10:2", ':'), (Items{"0", "10", "2"}));
}

TEST(SplitList, DropsEmptyItemsByDefault) {
  EXPECT_EQ(SplitList(""), Items{});
  EXPECT_EQ(SplitList(","), Items{});
  EXPECT_EQ(SplitList("a,,b,"), (Items{"a", "b"}));
  EXPECT_EQ(SplitList(" , a,  ,"), (Items{"a"}));
}

TEST(SplitList, KeepsEmptyItemsWhenAsked) {
  EXPECT_EQ(SplitList("", ',', true), (Items{""}));
  EXPECT_EQ(SplitList("a,,b,", ',', true), (Items{"a", "", "b", ""}));
  EXPECT_EQ(SplitList("5:", ':', true), (Items{"5", ""}));
  EXPECT_EQ(SplitList(" :2 ", ':', true), (Items{"", "2"}));
}

}  // namespace
}  // namespace deepcap
