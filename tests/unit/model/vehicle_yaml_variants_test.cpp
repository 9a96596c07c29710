// Variants of one valid quad, each changing one thing, for the rules the bad fixtures do not
// cover one by one.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "omni/model/vehicle.hpp"
#include "vehicle_test_support.hpp"

namespace omni::model {
namespace {

using testing::contains;
using testing::expect_names;
using testing::vehicle_error;

constexpr const char* kOrigin = "variant.yaml";

const std::string kValidQuad = R"(name: quad
mass_kg: 2.0
inertia_kg_m2: {xx: 0.03, yy: 0.03, zz: 0.05}
thrust_curve_factor: 1.0
geofence: {min_ned_m: [-5, -5, -3], max_ned_m: [5, 5, 0.5]}
rotor_defaults:
  k_T_n_per_rad2_s2: 8.5e-6
  k_Q_over_k_T_m: 0.016
  thrust_max_n: 13.0
  thrust_min_n: 0.5
  tilt_min_deg: -40
  tilt_max_deg: 40
  motor_tau_up_s: 0.0125
  motor_tau_down_s: 0.025
  servo_rate_max_rad_s: 20.94
rotors:
  - {position_frd_m: [0.18, 0.18, 0], spin: ccw, motor_output: 0, servo_output: 0}
  - {position_frd_m: [-0.18, -0.18, 0], spin: ccw, motor_output: 1, servo_output: 1}
  - {position_frd_m: [0.18, -0.18, 0], spin: cw, motor_output: 2, servo_output: 2}
  - {position_frd_m: [-0.18, 0.18, 0], spin: cw, motor_output: 3, servo_output: 3}
)";

// `text` with `from` replaced by `to`; `from` must occur exactly once.
std::string edit(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "not in the text: " << from;
  if (at == std::string::npos) return text;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "ambiguous: " << from;
  return text.replace(at, from.size(), to);
}

std::string variant(const std::string& from, const std::string& to) {
  return edit(kValidQuad, from, to);
}

VehicleSpec parse(const std::string& text) {
  return parse_vehicle_yaml(text, kOrigin);
}

// Parses `text`, expects the error to name `field`, and returns its reason.
std::string rejected(const std::string& text, const std::string& field) {
  const auto error = vehicle_error([&] { parse(text); });
  if (!error) {
    ADD_FAILURE() << "accepted, expected an error on " << field;
    return {};
  }
  expect_names(*error, kOrigin, field);
  return error->reason();
}

constexpr const char* kRotor0 = "{position_frd_m: [0.18, 0.18, 0], spin: ccw,";
constexpr const char* kRotor2 = "{position_frd_m: [0.18, -0.18, 0], spin: cw,";

TEST(VehicleYaml, BaseFileLoads) {
  const VehicleSpec vehicle = parse(kValidQuad);
  EXPECT_EQ(vehicle.rotors.size(), 4u);
  EXPECT_EQ(vehicle.com_offset_frd_m, Eigen::Vector3d::Zero());
}

// Rotor fields.

TEST(VehicleYaml, RotorEntryOverridesDefault) {
  const VehicleSpec vehicle =
      parse(variant(kRotor2, std::string(kRotor2) + " thrust_max_n: 10, tilt_min_deg: -20,"));
  EXPECT_DOUBLE_EQ(vehicle.rotors[2].thrust_max_n, 10.0);
  EXPECT_DOUBLE_EQ(vehicle.rotors[2].tilt_min_rad, -20.0 * std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(vehicle.rotors[1].thrust_max_n, 13.0);
  EXPECT_DOUBLE_EQ(vehicle.rotors[3].tilt_min_rad, -40.0 * std::numbers::pi / 180.0);
}

TEST(VehicleYaml, EveryRotorFieldCanComeFromTheEntryAlone) {
  const std::string all_in_entry =
      "{position_frd_m: [0.18, 0.18, 0], spin: ccw, k_T_n_per_rad2_s2: 1e-5, "
      "k_Q_over_k_T_m: 0.02, thrust_max_n: 9, thrust_min_n: 0, tilt_min_deg: -10, "
      "tilt_max_deg: 15, motor_tau_up_s: 0.01, motor_tau_down_s: 0.02, "
      "servo_rate_max_rad_s: 5, servo_tau_s: 0.03, servo_trim_deg: -2, servo_direction: -1,";
  const RotorSpec rotor = parse(variant(kRotor0, all_in_entry)).rotors[0];
  EXPECT_DOUBLE_EQ(rotor.k_T_n_per_rad2_s2, 1e-5);
  EXPECT_DOUBLE_EQ(rotor.k_Q_over_k_T_m, 0.02);
  EXPECT_DOUBLE_EQ(rotor.thrust_max_n, 9.0);
  EXPECT_DOUBLE_EQ(rotor.thrust_min_n, 0.0);
  EXPECT_DOUBLE_EQ(rotor.tilt_min_rad, -10.0 * std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(rotor.tilt_max_rad, 15.0 * std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(rotor.motor_tau_up_s, 0.01);
  EXPECT_DOUBLE_EQ(rotor.motor_tau_down_s, 0.02);
  EXPECT_DOUBLE_EQ(rotor.servo_rate_max_rad_s, 5.0);
  EXPECT_DOUBLE_EQ(rotor.servo_tau_s, 0.03);
  EXPECT_DOUBLE_EQ(rotor.servo_trim_rad, -2.0 * std::numbers::pi / 180.0);
  EXPECT_EQ(rotor.servo_direction, -1);
}

TEST(VehicleYaml, MissingRotorFieldWithoutDefaultNamesTheRotor) {
  const std::string reason =
      rejected(variant("  thrust_max_n: 13.0\n", ""), "rotors[0].thrust_max_n");
  EXPECT_TRUE(contains(reason, "rotor_defaults")) << reason;
}

TEST(VehicleYaml, MissingSpinIsNamed) {
  rejected(variant(kRotor2, "{position_frd_m: [0.18, -0.18, 0],"), "rotors[2].spin");
}

TEST(VehicleYaml, PerRotorKeysAreRejectedInDefaults) {
  const std::string reason =
      rejected(variant("rotor_defaults:\n", "rotor_defaults:\n  motor_output: 0\n"),
               "rotor_defaults.motor_output");
  EXPECT_TRUE(contains(reason, "each rotors entry")) << reason;
}

TEST(VehicleYaml, SpinAcceptsSignsAndNamesInAnyCase) {
  std::string text = edit(kValidQuad, "spin: ccw, motor_output: 0", "spin: CCW, motor_output: 0");
  text = edit(text, "spin: ccw, motor_output: 1", "spin: +1, motor_output: 1");
  text = edit(text, "spin: cw, motor_output: 2", "spin: -1, motor_output: 2");
  text = edit(text, "spin: cw, motor_output: 3", "spin: \"cw\", motor_output: 3");
  const VehicleSpec vehicle = parse(text);
  EXPECT_EQ(vehicle.rotors[0].spin, 1);
  EXPECT_EQ(vehicle.rotors[1].spin, 1);
  EXPECT_EQ(vehicle.rotors[2].spin, -1);
  EXPECT_EQ(vehicle.rotors[3].spin, -1);
}

TEST(VehicleYaml, SpinRejectsAnythingElse) {
  for (const std::string bad : {"2", "0", "up", "\"1\"", "[1]", "1.0"}) {
    SCOPED_TRACE(bad);
    const std::string reason =
        rejected(variant("spin: cw, motor_output: 2", "spin: " + bad + ", motor_output: 2"),
                 "rotors[2].spin");
    EXPECT_TRUE(contains(reason, "must be ccw (+1) or cw (-1)")) << reason;
  }
}

TEST(VehicleYaml, ServoDirectionMustBeASign) {
  rejected(variant(kRotor0, std::string(kRotor0) + " servo_direction: 0,"),
           "rotors[0].servo_direction");
}

TEST(VehicleYaml, OutputIndicesAreIntegersWithinPx4Arrays) {
  const std::string fraction =
      rejected(variant("motor_output: 2", "motor_output: 1.5"), "rotors[2].motor_output");
  EXPECT_TRUE(contains(fraction, "must be an integer, got 1.5")) << fraction;
  const std::string motor =
      rejected(variant("motor_output: 2", "motor_output: 12"), "rotors[2].motor_output");
  EXPECT_TRUE(contains(motor, "within [0, 11]")) << motor;
  const std::string servo =
      rejected(variant("servo_output: 2", "servo_output: 8"), "rotors[2].servo_output");
  EXPECT_TRUE(contains(servo, "within [0, 7]")) << servo;
  rejected(variant("servo_output: 2", "servo_output: -1"), "rotors[2].servo_output");
}

TEST(VehicleYaml, DuplicateServoOutputIsNamed) {
  const std::string reason =
      rejected(variant("servo_output: 3", "servo_output: 0"), "rotors[3].servo_output");
  EXPECT_EQ(reason, "0 is already used by rotors[0]");
}

TEST(VehicleYaml, CoincidentRotorsAreRejected) {
  rejected(variant("[-0.18, 0.18, 0]", "[0.18, 0.18, 0.0005]"), "rotors[3].position_frd_m");
}

TEST(VehicleYaml, ThrustAndTiltLimitsAreChecked) {
  EXPECT_EQ(
      rejected(variant("thrust_min_n: 0.5", "thrust_min_n: -0.1"), "rotor_defaults.thrust_min_n"),
      "must be >= 0, got -0.1");
  EXPECT_EQ(
      rejected(variant("thrust_max_n: 13.0", "thrust_max_n: 0"), "rotor_defaults.thrust_max_n"),
      "must be > 0, got 0");
  rejected(variant("tilt_min_deg: -40", "tilt_min_deg: -91"), "rotor_defaults.tilt_min_deg");
  rejected(variant("tilt_min_deg: -40", "tilt_min_deg: 5"), "rotor_defaults.tilt_min_deg");
  const std::string empty_range = rejected(
      variant("tilt_min_deg: -40\n  tilt_max_deg: 40", "tilt_min_deg: 0\n  tilt_max_deg: 0"),
      "rotor_defaults.tilt_min_deg");
  EXPECT_EQ(empty_range, "must be less than tilt_max_deg (0), got 0");
}

TEST(VehicleYaml, ThrustOrderBlamesTheRotorsOverride) {
  const std::string reason = rejected(
      variant(kRotor2, std::string(kRotor2) + " thrust_max_n: 0.4,"), "rotors[2].thrust_max_n");
  EXPECT_EQ(reason, "must be greater than thrust_min_n (0.5), got 0.4");
}

TEST(VehicleYaml, TimeConstantsAndRatesArePositive) {
  rejected(variant("motor_tau_up_s: 0.0125", "motor_tau_up_s: 0"), "rotor_defaults.motor_tau_up_s");
  // 25 ms written as 25 s.
  rejected(variant("motor_tau_down_s: 0.025", "motor_tau_down_s: 25"),
           "rotor_defaults.motor_tau_down_s");
  rejected(variant("servo_rate_max_rad_s: 20.94", "servo_rate_max_rad_s: -1"),
           "rotor_defaults.servo_rate_max_rad_s");
  rejected(variant(kRotor0, std::string(kRotor0) + " servo_tau_s: -0.01,"),
           "rotors[0].servo_tau_s");
  EXPECT_DOUBLE_EQ(
      parse(variant(kRotor0, std::string(kRotor0) + " servo_tau_s: 0,")).rotors[0].servo_tau_s,
      0.0);
  rejected(variant("k_Q_over_k_T_m: 0.016", "k_Q_over_k_T_m: 0"), "rotor_defaults.k_Q_over_k_T_m");
  rejected(variant("k_T_n_per_rad2_s2: 8.5e-6", "k_T_n_per_rad2_s2: -8.5e-6"),
           "rotor_defaults.k_T_n_per_rad2_s2");
}

TEST(VehicleYaml, InfinityIsRejected) {
  const std::string reason =
      rejected(variant("thrust_max_n: 13.0", "thrust_max_n: .inf"), "rotor_defaults.thrust_max_n");
  EXPECT_EQ(reason, "must be a finite number, got .inf");
}

TEST(VehicleYaml, BadDefaultIsReportedEvenWhenEveryRotorOverridesIt) {
  std::string text = variant("servo_rate_max_rad_s: 20.94", "servo_rate_max_rad_s: fast");
  for (const char* output :
       {"servo_output: 0}", "servo_output: 1}", "servo_output: 2}", "servo_output: 3}"}) {
    text.replace(
        text.find(output), std::string(output).size(),
        std::string(output).insert(std::string(output).size() - 1, ", servo_rate_max_rad_s: 10"));
  }
  EXPECT_EQ(rejected(text, "rotor_defaults.servo_rate_max_rad_s"), "must be a number, got fast");
}

// Tilt axes.

TEST(VehicleYaml, TiltAxisIsNormalisedWhenGiven) {
  const VehicleSpec vehicle =
      parse(variant(kRotor0, std::string(kRotor0) + " tilt_axis_frd: [0, 2, 0],"));
  EXPECT_EQ(vehicle.rotors[0].tilt_axis_frd, Eigen::Vector3d(0.0, 1.0, 0.0));
  EXPECT_TRUE(vehicle.rotors[1].tilt_axis_frd.isApprox(
      Eigen::Vector3d(-std::numbers::sqrt2 / 2, -std::numbers::sqrt2 / 2, 0.0)));
}

TEST(VehicleYaml, TiltAxisMustLieInTheRotorPlane) {
  const std::string reason =
      rejected(variant(kRotor0, std::string(kRotor0) + " tilt_axis_frd: [1, 0, 0.1],"),
               "rotors[0].tilt_axis_frd");
  EXPECT_TRUE(contains(reason, "x-y plane")) << reason;
}

TEST(VehicleYaml, TiltAxisMustBeThreeNumbers) {
  rejected(variant(kRotor0, std::string(kRotor0) + " tilt_axis_frd: [1, 0],"),
           "rotors[0].tilt_axis_frd");
  rejected(variant(kRotor0, std::string(kRotor0) + " tilt_axis_frd: [1, x, 0],"),
           "rotors[0].tilt_axis_frd[1]");
}

TEST(VehicleYaml, RotorOnTheBodyAxisNeedsAnExplicitTiltAxis) {
  const std::string on_axis = "{position_frd_m: [0, 0, -0.1], spin: ccw,";
  rejected(variant(kRotor0, on_axis), "rotors[0].tilt_axis_frd");
  const VehicleSpec vehicle =
      parse(variant(kRotor0, std::string(on_axis) + " tilt_axis_frd: [1, 0, 0],"));
  EXPECT_EQ(vehicle.rotors[0].tilt_axis_frd, Eigen::Vector3d::UnitX());
}

// Rotor list.

TEST(VehicleYaml, RotorsMustBeAListOfMaps) {
  const std::string text = kValidQuad.substr(0, kValidQuad.find("rotors:\n")) + "rotors: 4\n";
  EXPECT_TRUE(contains(rejected(text, "rotors"), "must be a list")) << text;
  rejected(variant(std::string(kRotor2) + " motor_output: 2, servo_output: 2}", "[1, 2]"),
           "rotors[2]");
}

// Body.

TEST(VehicleYaml, InertiaAsRowsIsAccepted) {
  const VehicleSpec vehicle = parse(variant("{xx: 0.03, yy: 0.03, zz: 0.05}",
                                            "[[0.03, 0.001, 0], [0.001, 0.03, 0], [0, 0, 0.05]]"));
  EXPECT_DOUBLE_EQ(vehicle.inertia_kg_m2(0, 1), 0.001);
  EXPECT_DOUBLE_EQ(vehicle.inertia_kg_m2(1, 0), 0.001);
}

TEST(VehicleYaml, InertiaProductsFillBothTriangles) {
  const VehicleSpec vehicle = parse(
      variant("{xx: 0.03, yy: 0.03, zz: 0.05}", "{xx: 0.03, yy: 0.03, zz: 0.05, xz: -0.002}"));
  EXPECT_DOUBLE_EQ(vehicle.inertia_kg_m2(0, 2), -0.002);
  EXPECT_DOUBLE_EQ(vehicle.inertia_kg_m2(2, 0), -0.002);
}

TEST(VehicleYaml, InertiaMustBeSymmetric) {
  const std::string reason = rejected(variant("{xx: 0.03, yy: 0.03, zz: 0.05}",
                                              "[[0.03, 0.001, 0], [0.002, 0.03, 0], [0, 0, 0.05]]"),
                                      "inertia_kg_m2");
  EXPECT_TRUE(contains(reason, "symmetric")) << reason;
}

TEST(VehicleYaml, InertiaMustBePhysical) {
  rejected(variant("zz: 0.05", "zz: 0"), "inertia_kg_m2.zz");
  rejected(variant("zz: 0.05", "zz: 0.5"), "inertia_kg_m2");  // a typo: 0.5 for 0.05
  rejected(variant("zz: 0.05", "zz: 0.05, ixy: 0"), "inertia_kg_m2.ixy");
  rejected(variant("{xx: 0.03, yy: 0.03, zz: 0.05}", "{xx: 0.03, yy: 0.03}"), "inertia_kg_m2.zz");
  rejected(variant("{xx: 0.03, yy: 0.03, zz: 0.05}", "0.03"), "inertia_kg_m2");
}

TEST(VehicleYaml, DragTakesADiagonalOrRows) {
  const VehicleSpec diagonal = parse(variant("thrust_curve_factor",
                                             "drag_translational_n_s_per_m: [0.1, 0.2, 0.3]\n"
                                             "thrust_curve_factor"));
  EXPECT_EQ(diagonal.drag_translational.diagonal(), Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_DOUBLE_EQ(diagonal.drag_translational(0, 1), 0.0);
  const VehicleSpec rows = parse(
      variant("thrust_curve_factor",
              "drag_rotational_n_m_s_per_rad: [[0.01, 0.001, 0], [0, 0.01, 0], [0, 0, 0.02]]\n"
              "thrust_curve_factor"));
  EXPECT_DOUBLE_EQ(rows.drag_rotational(0, 1), 0.001);
  EXPECT_DOUBLE_EQ(rows.drag_rotational(1, 0), 0.0);
}

TEST(VehicleYaml, DragMustNotFeedEnergyIn) {
  rejected(variant("thrust_curve_factor",
                   "drag_translational_n_s_per_m: [0.1, -0.2, 0.3]\nthrust_curve_factor"),
           "drag_translational_n_s_per_m[1]");
  rejected(variant("thrust_curve_factor",
                   "drag_rotational_n_m_s_per_rad: [[0.01, 0.1, 0], [0.1, 0.01, 0], [0, 0, 0.02]]"
                   "\nthrust_curve_factor"),
           "drag_rotational_n_m_s_per_rad");
}

TEST(VehicleYaml, ComOffsetIsRead) {
  const VehicleSpec vehicle = parse(variant(
      "thrust_curve_factor", "com_offset_frd_m: [0.01, -0.005, 0.02]\nthrust_curve_factor"));
  EXPECT_EQ(vehicle.com_offset_frd_m, Eigen::Vector3d(0.01, -0.005, 0.02));
}

TEST(VehicleYaml, ScalarRangesAtTheTopLevel) {
  rejected(variant("mass_kg: 2.0", "mass_kg: 0"), "mass_kg");
  rejected(variant("mass_kg: 2.0", "mass_kg: \"2.0\""), "mass_kg");
  rejected(variant("thrust_curve_factor: 1.0", "thrust_curve_factor: 1.5"), "thrust_curve_factor");
  rejected(variant("thrust_curve_factor: 1.0",
                   "thrust_curve_factor: 1.0\ntilt_thrust_loss_per_rad: -0.1"),
           "tilt_thrust_loss_per_rad");
}

TEST(VehicleYaml, ThrustLossMustLeaveThrustAtFullTilt) {
  // 0.9 per rad leaves thrust over 40 degrees of tilt, but not over 90.
  const std::string lossy = variant("thrust_curve_factor: 1.0",
                                    "thrust_curve_factor: 1.0\ntilt_thrust_loss_per_rad: 0.9");
  EXPECT_DOUBLE_EQ(parse(lossy).tilt_thrust_loss_per_rad, 0.9);
  rejected(edit(lossy, "tilt_max_deg: 40", "tilt_max_deg: 90"), "tilt_thrust_loss_per_rad");
}

TEST(VehicleYaml, VehicleMustBeAbleToHoverAndDescend) {
  const std::string heavy = rejected(variant("mass_kg: 2.0", "mass_kg: 6.0"), "mass_kg");
  EXPECT_TRUE(contains(heavy, "cannot hover")) << heavy;
  const std::string light = rejected(variant("mass_kg: 2.0", "mass_kg: 0.2"), "mass_kg");
  EXPECT_TRUE(contains(light, "cannot descend")) << light;
}

TEST(VehicleYaml, NameMustBePlain) {
  rejected(variant("name: quad", "name: \"my quad\""), "name");
  rejected(variant("name: quad", "name: \"\""), "name");
  rejected(variant("name: quad", "name: [quad]"), "name");
  EXPECT_EQ(parse(variant("name: quad", "name: quad_2.v-1")).name, "quad_2.v-1");
}

TEST(VehicleYaml, GeofenceMinMustBeBelowMax) {
  const std::string reason =
      rejected(variant("max_ned_m: [5, 5, 0.5]", "max_ned_m: [5, 5, -3]"), "geofence.max_ned_m");
  EXPECT_TRUE(contains(reason, "on z")) << reason;
  rejected(variant("max_ned_m: [5, 5, 0.5]", "max_ned_m: [5, 5, 0.5], z_max_m: 3"),
           "geofence.z_max_m");
  rejected(variant(", max_ned_m: [5, 5, 0.5]", ""), "geofence.max_ned_m");
}

// Keys.

TEST(VehicleYaml, UnknownKeyWithoutACloseMatchListsTheChoices) {
  const std::string reason = rejected(variant("name: quad", "name: quad\ncolour: red"), "colour");
  EXPECT_TRUE(contains(reason, "expected one of: name mass_kg")) << reason;
}

TEST(VehicleYaml, UnknownRotorKeySuggestsTheClosest) {
  const std::string reason =
      rejected(variant(kRotor0, std::string(kRotor0) + " servo_trim: 1,"), "rotors[0].servo_trim");
  EXPECT_EQ(reason, "unknown key, did you mean 'servo_trim_deg'?");
}

TEST(VehicleYaml, DuplicateKeyIsRejected) {
  EXPECT_EQ(rejected(variant("mass_kg: 2.0", "mass_kg: 2.0\nmass_kg: 2.5"), "mass_kg"),
            "duplicate key");
}

// Whole file.

TEST(VehicleYaml, EmptyOrNonMapDocumentsAreRejected) {
  EXPECT_TRUE(contains(rejected("", ""), "empty"));
  EXPECT_TRUE(contains(rejected("# only a comment\n", ""), "empty"));
  EXPECT_TRUE(contains(rejected("- 1\n- 2\n", ""), "top level must be a map"));
  EXPECT_TRUE(contains(rejected("~\n", ""), "no map of keys"));
}

TEST(VehicleYaml, OnlyOneDocumentIsAllowed) {
  EXPECT_TRUE(contains(rejected(kValidQuad + "---\nname: other\n", ""), "more than one YAML"));
  EXPECT_TRUE(contains(rejected(kValidQuad + "...\nname: other\n", ""), "more than one YAML"));
  EXPECT_EQ(parse("%YAML 1.2\n---\n" + kValidQuad + "...\n# trailing comment\n").name, "quad");
  EXPECT_EQ(parse("--- # the vehicle\n" + kValidQuad).name, "quad");
}

// yaml-cpp 0.7's LoadAll never returns on this; the loader must still answer.
TEST(VehicleYaml, LeadingCommaIsRejectedNotHung) {
  const std::string reason = rejected("# a comment\n, name: quad\n", "");
  EXPECT_TRUE(contains(reason, "malformed YAML")) << reason;
}

TEST(VehicleYaml, MalformedYamlGivesTheLine) {
  const std::string reason = rejected(variant("mass_kg: 2.0", "mass_kg: [2.0"), "");
  EXPECT_TRUE(contains(reason, "malformed YAML at line")) << reason;
}

}  // namespace
}  // namespace omni::model
