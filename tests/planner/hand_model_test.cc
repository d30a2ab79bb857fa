// The hand's own rules: defaults that follow the tip, validation order and messages.
#include "planner/hand_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

namespace grasp::planner {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(HandModelTest, LinkAndSpacingDefaultsFollowTheTipRadius) {
  // Issue 11: the CLI rescaled them (2.5 r) and the library did not (0.022 m fixed), so the
  // same tip gave different hands. Now the hand's accessors are the one rule.
  HandModel hand{};
  EXPECT_DOUBLE_EQ(hand.finger_link_radius(), 0.007);
  EXPECT_DOUBLE_EQ(hand.min_tip_spacing(), 0.022);
  hand.tip_radius = 0.008;
  EXPECT_DOUBLE_EQ(hand.finger_link_radius(), 0.7 * 0.008);
  EXPECT_DOUBLE_EQ(hand.min_tip_spacing(), 2.2 * 0.008);
  EXPECT_DOUBLE_EQ(hand.crease_reach(), 0.5 * 0.008);
  // Given values win.
  hand.link_radius = 0.003;
  hand.min_spacing = 0.05;
  EXPECT_DOUBLE_EQ(hand.finger_link_radius(), 0.003);
  EXPECT_DOUBLE_EQ(hand.min_tip_spacing(), 0.05);
  EXPECT_NO_THROW(ValidateHand(hand));
}

TEST(HandModelTest, FingertipCentreIsOnTheOutwardNormalAtTheTipRadius) {
  HandModel hand;
  hand.tip_radius = 0.012;
  hand.tip_curvature = -20.0;  // a cup: the spring model's centre would be p + n / κ_f, not this
  const Eigen::Vector3d c = hand.FingertipCentre(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0, -1));
  EXPECT_TRUE(c.isApprox(Eigen::Vector3d(1, 2, 3 - 0.012)));
}

TEST(HandModelTest, ATipRadiusInMillimetresIsNamedWithItsUnit) {
  // Issue 11: --tip-radius 10 said "hand.min_spacing = 25: must be below max_span", a field
  // the user never set, and no word of units.
  HandModel hand;
  hand.tip_radius = 10;
  EXPECT_THAT([&] { ValidateHand(hand); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("hand.tip_radius = 10"), HasSubstr("metres"), HasSubstr("max_span = 0.25"))));
}

TEST(HandModelTest, ADerivedFieldIsNamedAsDerived) {
  HandModel hand;
  hand.tip_radius = 0.12;  // fits the span twice (0.24 < 0.25), but its default spacing (0.264) does not
  EXPECT_THAT([&] { ValidateHand(hand); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("hand.min_spacing (default 2.2 × tip_radius) = 0.264"), HasSubstr("max_span"))));
  hand.min_spacing = 0.245;
  EXPECT_NO_THROW(ValidateHand(hand));
  hand.link_radius = 0.2;
  EXPECT_THAT([&] { ValidateHand(hand); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("hand.link_radius = 0.2: must be below tip_radius")));
}

}  // namespace
}  // namespace grasp::planner
