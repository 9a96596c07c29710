#include "omni/model/vehicle_file_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "omni/model/vehicle.hpp"

namespace omni::model {
namespace {

TEST(VehicleFileError, WhatJoinsFileFieldAndReason) {
  const VehicleFileError error("x500.yaml", "rotors[2].tilt_max_deg",
                               "must be within [0, 90], got 120");
  EXPECT_EQ(std::string(error.what()),
            "x500.yaml: rotors[2].tilt_max_deg: must be within [0, 90], got 120");
  EXPECT_EQ(error.file(), "x500.yaml");
  EXPECT_EQ(error.field(), "rotors[2].tilt_max_deg");
  EXPECT_EQ(error.reason(), "must be within [0, 90], got 120");
}

TEST(VehicleFileError, WholeFileErrorsLeaveTheFieldOut) {
  const VehicleFileError error("x500.yaml", "", "no such vehicle file");
  EXPECT_EQ(std::string(error.what()), "x500.yaml: no such vehicle file");
  EXPECT_TRUE(error.field().empty());
}

TEST(VehicleFileError, IsARuntimeError) {
  try {
    throw VehicleFileError("a.yaml", "b", "c");
  } catch (const std::runtime_error& error) {
    EXPECT_EQ(std::string(error.what()), "a.yaml: b: c");
  }
}

TEST(VehicleSpec, HoverThrustIsNanWithoutRotors) {
  VehicleSpec vehicle;
  vehicle.mass_kg = 1.0;
  EXPECT_TRUE(std::isnan(vehicle.hover_thrust_n()));
}

TEST(Geofence, ContainsIsInclusive) {
  const Geofence fence{Eigen::Vector3d(-1.0, -2.0, -3.0), Eigen::Vector3d(1.0, 2.0, 0.5)};
  EXPECT_TRUE(fence.contains(Eigen::Vector3d::Zero()));
  EXPECT_TRUE(fence.contains(Eigen::Vector3d(1.0, -2.0, 0.5)));
  EXPECT_FALSE(fence.contains(Eigen::Vector3d(0.0, 0.0, 0.6)));
  EXPECT_FALSE(fence.contains(Eigen::Vector3d(-1.1, 0.0, 0.0)));
}

}  // namespace
}  // namespace omni::model
