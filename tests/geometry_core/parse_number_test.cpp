// The one strict number rule (core/parse_number.h): the whole string, or nothing.
#include "core/parse_number.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

using namespace ecgtwin;

TEST(ParseNumber, WholeStringOrNothing) {
  EXPECT_EQ(parse_double("2.5"), 2.5);
  EXPECT_EQ(parse_double(" -1e3"), -1000.0); // leading blanks, as strtod
  EXPECT_FALSE(parse_double(""));
  EXPECT_FALSE(parse_double(" "));
  EXPECT_FALSE(parse_double("2.5 "));
  EXPECT_FALSE(parse_double("2.5mm"));
  EXPECT_FALSE(parse_double("1,5"));
  EXPECT_FALSE(parse_double(std::string("1\0" "5", 3))); // an embedded NUL is not the end
  EXPECT_FALSE(parse_double("1e999"));                   // overflow refused
  const std::optional<double> tiny = parse_double("1e-400"); // underflow rounds, as strtod
  ASSERT_TRUE(tiny);
  EXPECT_EQ(*tiny, 0.0);
  EXPECT_TRUE(std::isinf(*parse_double("inf"))); // callers that need finite numbers check
}

TEST(ParseNumber, IntegersAndTheirRange) {
  EXPECT_EQ(parse_long("-42"), -42L);
  EXPECT_FALSE(parse_long("4.2"));
  EXPECT_FALSE(parse_long("99999999999999999999"));
  EXPECT_EQ(parse_int("2147483647"), 2147483647);
  EXPECT_FALSE(parse_int("2147483648"));
  EXPECT_FALSE(parse_int("12a"));
  EXPECT_FALSE(parse_int(""));
}

// Random finite doubles written with 17 significant digits read back bit for bit.
TEST(ParseNumber, RoundTripsRandomDoubles) {
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> mantissa(-1, 1);
  std::uniform_int_distribution<int> exponent(-300, 300);
  for (int i = 0; i < 2000; ++i) {
    const double v = std::ldexp(mantissa(rng), exponent(rng));
    char text[64];
    std::snprintf(text, sizeof text, "%.17g", v);
    const std::optional<double> back = parse_double(text);
    ASSERT_TRUE(back) << text;
    EXPECT_EQ(*back, v) << text;
  }
}
