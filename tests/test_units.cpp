#include <gtest/gtest.h>

#include "emdem/core/error.hpp"
#include "emdem/core/units.hpp"

using namespace emdem;

TEST(Units, ConvertsToSI) {
  EXPECT_DOUBLE_EQ(parse_in("1.5 mm", dims::length, "k"), 1.5e-3);
  EXPECT_DOUBLE_EQ(parse_in("2500 kg/m^3", dims::density, "k"), 2500);
  EXPECT_DOUBLE_EQ(parse_in("2.5 g/cm^3", dims::density, "k"), 2500);
  EXPECT_DOUBLE_EQ(parse_in("70 GPa", dims::pressure, "k"), 7e10);
  EXPECT_DOUBLE_EQ(parse_in("-9.81 m/s^2", dims::acceleration, "k"), -9.81);
  EXPECT_NEAR(parse_in("180 deg/s", dims::angular_velocity, "k"), 3.141592653589793, 1e-15);
  EXPECT_DOUBLE_EQ(parse_in("5.56e6 ohm m", dims::resistivity, "k"), 5.56e6);
  EXPECT_DOUBLE_EQ(parse_in("1e-3", dims::length, "k"), 1e-3);  // bare number is SI
  EXPECT_DOUBLE_EQ(parse_in("10 N/m^3", dims::stiffness_per_area, "k"), 10);
  EXPECT_DOUBLE_EQ(parse_in("-0.05 1/s", dims::strain_rate, "k"), -0.05);  // a strain rate
  EXPECT_DOUBLE_EQ(parse_in("0.2 /s", dims::strain_rate, "k"), 0.2);
  EXPECT_DOUBLE_EQ(parse_in("3 1/ms", dims::strain_rate, "k"), 3000);
}

TEST(Units, RejectsWrongDimensionAndUnknownUnits) {
  try {
    parse_in("3 mm", dims::time, "case.toml:4: key 'simulation.dt'");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.dt"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("dimension"), std::string::npos);
  }
  EXPECT_THROW(parse_in("3 furlong", dims::length, "k"), Error);
  EXPECT_THROW(parse_in("mm", dims::length, "k"), Error);
}
