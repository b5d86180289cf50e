#include "core/units.hpp"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/params.hpp"

namespace granpen {
namespace {

using ::testing::HasSubstr;

TEST(Units, SuffixesConvertToSI) {
  EXPECT_DOUBLE_EQ(parse_quantity("28.6mm", Dimension::kLength, "radius"), 28.6e-3);
  EXPECT_DOUBLE_EQ(parse_quantity(" 28.6 mm ", Dimension::kLength, "radius"), 28.6e-3);
  EXPECT_DOUBLE_EQ(parse_quantity("30deg", Dimension::kAngle, "Theta"), std::numbers::pi / 6);
  EXPECT_DOUBLE_EQ(parse_quantity("2.1kPa", Dimension::kPressure, "C"), 2100.0);
  EXPECT_DOUBLE_EQ(parse_quantity("15kN/m3", Dimension::kUnitWeight, "gamma"), 15000.0);
  EXPECT_DOUBLE_EQ(parse_quantity("1e-3m", Dimension::kLength, "radius"), 1e-3);
  EXPECT_DOUBLE_EQ(parse_quantity("+2 m", Dimension::kLength, "radius"), 2.0);
  EXPECT_THROW(parse_quantity("1e-3", Dimension::kLength, "radius"), InputError);  // no unit
}

TEST(Units, BadUnitsAndNumbersNameTheParameter) {
  try {
    parse_quantity("28.6 parsecs", Dimension::kLength, "radius R");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("radius R"));
    EXPECT_THAT(e.what(), HasSubstr("parsecs"));
    EXPECT_THAT(e.what(), HasSubstr("mm"));
  }
  EXPECT_THROW(parse_quantity("30 kPa", Dimension::kAngle, "Theta"), InputError);
  EXPECT_THROW(parse_quantity("abc", Dimension::kLength, "R"), InputError);
  EXPECT_THROW(parse_quantity("", Dimension::kLength, "R"), InputError);
  EXPECT_THROW(parse_quantity("nan", Dimension::kLength, "R"), InputError);
  EXPECT_THROW(parse_quantity("inf mm", Dimension::kLength, "R"), InputError);
  EXPECT_THROW(parse_quantity("1e400", Dimension::kLength, "R"), InputError);
  EXPECT_THROW(parse_quantity("1e308 km", Dimension::kLength, "R"), InputError);
}

TEST(Range, MessagesNameValueAndRange) {
  try {
    params::kFrictionAngle.check(95.0 * kDegree);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "friction angle phi = 95 deg must be in (0, 60] deg");
  }
  try {
    params::kRadius.check(-1.0);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "radius R = -1 m must be in (0, 1000] m");
  }
  EXPECT_NO_THROW(params::kFrictionAngle.check(60.0 * kDegree));
  EXPECT_THROW(params::kFrictionAngle.check(0.0), InputError);
  EXPECT_THROW(params::kHalfAngle.check(std::nan("")), InputError);
  EXPECT_THROW(params::kPackingFraction.check(1.0), InputError);
  EXPECT_NO_THROW(params::kCohesion.check(0.0));
}

}  // namespace
}  // namespace granpen
