// One bad file per class of error, from tests/data/vehicles/: each must be rejected with the
// field named and a reason a person can act on.

#include <gtest/gtest.h>

#include <ostream>
#include <string>

#include "omni/model/vehicle.hpp"
#include "vehicle_test_support.hpp"

namespace omni::model {
namespace {

using testing::contains;
using testing::expect_names;
using testing::source_path;
using testing::vehicle_error;

struct BadFixture {
  std::string file;    // in tests/data/vehicles/
  std::string field;   // expected field(); empty for whole-file errors
  std::string reason;  // a part of the expected reason()
};

void PrintTo(const BadFixture& fixture, std::ostream* out) {
  *out << fixture.file;
}

class BadVehicleFile : public ::testing::TestWithParam<BadFixture> {};

TEST_P(BadVehicleFile, IsRejectedNamingFileAndField) {
  const BadFixture& fixture = GetParam();
  const std::string path = source_path("tests/data/vehicles/" + fixture.file).string();
  const auto error = vehicle_error([&] { load_vehicle_file(path); });
  ASSERT_TRUE(error.has_value()) << fixture.file << " loaded";
  expect_names(*error, path, fixture.field);
  EXPECT_TRUE(contains(error->reason(), fixture.reason)) << error->what();
}

INSTANTIATE_TEST_SUITE_P(
    OnePerErrorClass, BadVehicleFile,
    ::testing::Values(
        BadFixture{"wrong_type.yaml", "rotors[2].thrust_max_n",
                   "must be a number, got the string \"13\""},
        BadFixture{"non_finite.yaml", "rotor_defaults.k_T_n_per_rad2_s2",
                   "must be a finite number, got .nan"},
        BadFixture{"out_of_range.yaml", "rotors[2].tilt_max_deg",
                   "must be within [0, 90], got 120"},
        BadFixture{"inertia_not_positive_definite.yaml", "inertia_kg_m2",
                   "must be positive definite"},
        BadFixture{"too_few_rotors.yaml", "rotors", "must list between 4 and 8 rotors, got 3"},
        BadFixture{"too_many_rotors.yaml", "rotors", "must list between 4 and 8 rotors, got 9"},
        BadFixture{"duplicate_output.yaml", "rotors[3].motor_output",
                   "1 is already used by rotors[1]"},
        BadFixture{"unknown_key.yaml", "rotor_defaults.thrust_max_N",
                   "unknown key, did you mean 'thrust_max_n'?"},
        BadFixture{"missing_key.yaml", "mass_kg", "required key is missing"},
        BadFixture{"bad_tilt_axis.yaml", "rotors[0].tilt_axis_frd",
                   "must be a nonzero vector, got [0, 0, 0]"},
        BadFixture{"malformed.yaml", "", "malformed YAML at line 7"}),
    [](const ::testing::TestParamInfo<BadFixture>& info) {
      return info.param.file.substr(0, info.param.file.find('.'));
    });

TEST(BadVehicleFile, OutOfRangeMessageReadsAsDocumented) {
  const std::string path = source_path("tests/data/vehicles/out_of_range.yaml").string();
  const auto error = vehicle_error([&] { load_vehicle_file(path); });
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(std::string(error->what()),
            path + ": rotors[2].tilt_max_deg: must be within [0, 90], got 120");
}

TEST(BadVehicleFile, MissingFileIsNamed) {
  const std::string path = source_path("tests/data/vehicles/no_such_vehicle.yaml").string();
  const auto error = vehicle_error([&] { load_vehicle_file(path); });
  ASSERT_TRUE(error.has_value());
  expect_names(*error, path, "");
  EXPECT_EQ(std::string(error->what()), path + ": no such vehicle file");
}

TEST(BadVehicleFile, DirectoryIsNotAVehicleFile) {
  const std::string path = source_path("tests/data/vehicles").string();
  const auto error = vehicle_error([&] { load_vehicle_file(path); });
  ASSERT_TRUE(error.has_value());
  expect_names(*error, path, "");
  EXPECT_TRUE(contains(error->reason(), "not a regular file")) << error->what();
}

}  // namespace
}  // namespace omni::model
