// The cycle check behind goal_order in specs and "before/after" in sentences.
#include "server/mission/goal_order.hpp"

#include <gtest/gtest.h>

namespace plansim::mission {
namespace {

TEST(GoalOrder, ADiamondHasNoCycle) {
    EXPECT_FALSE(order_cycle({{"a", "b"}, {"a", "c"}, {"b", "d"}, {"c", "d"}}));
    EXPECT_FALSE(order_cycle({}));
}

TEST(GoalOrder, ALongCycleIsFoundWithThePairThatClosesIt) {
    const auto cycle = order_cycle({{"a", "b"}, {"x", "y"}, {"b", "c"}, {"c", "a"}});
    ASSERT_TRUE(cycle);
    EXPECT_EQ(*cycle, std::make_pair(std::string("c"), std::string("a")));
}

TEST(GoalOrder, AGoalOrderedAfterItselfIsACycle) { EXPECT_TRUE(order_cycle({{"a", "a"}})); }

}  // namespace
}  // namespace plansim::mission
