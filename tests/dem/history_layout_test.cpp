// The contact kernels use the history layout as compile-time constants (HistoryLayout); it
// must agree with the run-time layout ContactModel::from_spec builds, for every combination.
#include <gtest/gtest.h>

#include "dem/contact_model.hpp"

namespace granpen::dem {
namespace {

template <RollingModel R, bool Twist, bool Bond>
void expect_layout() {
  ContactSpec s;
  s.youngs_modulus = 1e7;
  s.poisson_ratio = 0.3;
  s.restitution = 0.5;
  s.friction_pp = 0.5;
  s.rolling = R;
  s.twisting = Twist ? TwistingModel::kJiang : TwistingModel::kNone;
  s.epsd3_mu_r = 0.02;
  s.cohesion = Bond ? 10.0 : 0.0;
  const ContactModel m = ContactModel::from_spec(s);
  using L = HistoryLayout<R, Twist, Bond>;
  SCOPED_TRACE(m.describe());
  EXPECT_EQ(m.stride, L::kStride);
  EXPECT_EQ(m.wall_stride, L::kWallStride);
  if (R != RollingModel::kNone) EXPECT_EQ(m.off_rolling, L::kOffRolling);
  else EXPECT_EQ(m.off_rolling, -1);
  if (Twist) EXPECT_EQ(m.off_twisting, L::kOffTwisting);
  else EXPECT_EQ(m.off_twisting, -1);
  if (Bond) EXPECT_EQ(m.off_bond, L::kOffBond);
  else EXPECT_EQ(m.off_bond, -1);
}

template <RollingModel R>
void expect_all() {
  expect_layout<R, false, false>();
  expect_layout<R, false, true>();
  expect_layout<R, true, false>();
  expect_layout<R, true, true>();
}

TEST(HistoryLayout, MatchesFromSpecForEveryCombination) {
  expect_all<RollingModel::kNone>();
  expect_all<RollingModel::kJiang>();
  expect_all<RollingModel::kEpsd3>();
  // the largest record: 3 tangential + 3 rolling + 1 twisting + 1 bond
  EXPECT_EQ((HistoryLayout<RollingModel::kJiang, true, true>::kStride), 8);
}

}  // namespace
}  // namespace granpen::dem
