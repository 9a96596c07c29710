// Our B against the paper's B (Cristobal et al., §IV-B) for the X500 in the file's rotor order,
// which is the paper's: 1 front-right, 2 rear-left, 3 front-left, 4 rear-right; 1 and 2 ccw.
//
// The paper's B is 6 x 12 with a zero column for each rotor's longitudinal force; dropping
// those gives our 6 x 8 layout, columns (lat_i, ver_i), rows (tau_x, tau_y, tau_z, f_x, f_y, f_z).
// Its k_Q is our k_Q/k_T (0.016 m), l = 0.25 m, k_x = sqrt(2)/2.
//
// Sign conventions, ours: body FRD, thrust along -z (up), torques about the body origin,
// t_i = e_z x a_i (a_i along the arm, outwards), positive tilt right-handed about a_i, drag
// torque -s_i (k_Q/k_T) f_i with s_i = +1 for ccw seen from above. Where the paper differs:
// - Row signs: with the lateral drag torque off, B_ours = S B_paper exactly, with
//   S = diag(+1, -1, -1, -1, +1, -1) on (tau_x, tau_y, tau_z, f_x, f_y, f_z). No change of
//   axes explains that S, with either sign of u: a rotation flips a torque row with its force
//   row, a mirror flips them oppositely, and here tau_z/f_z agree while tau_x/f_x and
//   tau_y/f_y disagree. So the paper mixes conventions between its torque and force rows; its
//   f_z = +ver counts thrust up as positive, where FRD has thrust up along -z.
// - Its moment equation gives the lateral tau_z terms signs (-, +, +, -) over rotors 1..4;
//   its B has -l in all four, and so (up to S) do we: a tilt about the outward arm pushes every
//   rotor the same way round. We follow the B and the geometry, not the moment equation.
// - It drops the lateral part of the drag torque. With it on (our default), each lateral
//   column gains tau_x and tau_y entries of magnitude (k_Q/k_T) k_x = 0.01131 N*m/N, signs:
//       rotor 1: (+, -)   rotor 2: (-, +)   rotor 3: (+, +)   rotor 4: (-, -)
//   i.e. -s_i (k_Q/k_T) t_i with t_1 = k_x(-1, 1), t_2 = k_x(1, -1), t_3 = k_x(1, 1),
//   t_4 = k_x(-1, -1).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "omni/model/effectiveness_matrix.hpp"
#include "omni/model/rotor_force_split.hpp"
#include "physics_test_support.hpp"

namespace omni::model {
namespace {

using testing::x500;

constexpr double kL = 0.25;
constexpr double kKx = std::numbers::sqrt2 / 2.0;
constexpr double kKq = 0.016;

// The paper's B^T, row by row as printed (lon, lat, ver for rotors 1..4), columns
// (tau_x, tau_y, tau_z, f_x, f_y, f_z).
Eigen::Matrix<double, 12, 6> paper_b_transposed() {
  Eigen::Matrix<double, 12, 6> bt;
  // clang-format off
  bt <<       0,        0,     0,    0,    0, 0,
              0,        0,   -kL,  kKx,  kKx, 0,
       -kKx * kL, -kKx * kL, -kKq,    0,    0, 1,
              0,        0,     0,    0,    0, 0,
              0,        0,   -kL, -kKx, -kKx, 0,
        kKx * kL,  kKx * kL, -kKq,    0,    0, 1,
              0,        0,     0,    0,    0, 0,
              0,        0,   -kL, -kKx,  kKx, 0,
        kKx * kL, -kKx * kL,  kKq,    0,    0, 1,
              0,        0,     0,    0,    0, 0,
              0,        0,   -kL,  kKx, -kKx, 0,
       -kKx * kL,  kKx * kL,  kKq,    0,    0, 1;
  // clang-format on
  return bt;
}

// The paper's B without its longitudinal columns: 6 x 8 in our (lat_i, ver_i) layout.
EffectivenessMatrix paper_b_without_longitudinal() {
  const Eigen::Matrix<double, 12, 6> bt = paper_b_transposed();
  EffectivenessMatrix b(6, 8);
  for (int i = 0; i < 4; ++i) {
    b.col(lateral_index(i)) = bt.row(3 * i + 1).transpose();
    b.col(vertical_index(i)) = bt.row(3 * i + 2).transpose();
  }
  return b;
}

TEST(EffectivenessPaper, LongitudinalColumnsOfThePaperAreZero) {
  const Eigen::Matrix<double, 12, 6> bt = paper_b_transposed();
  for (int i = 0; i < 4; ++i) EXPECT_EQ(bt.row(3 * i).cwiseAbs().maxCoeff(), 0.0);
}

TEST(EffectivenessPaper, WithoutLateralDragMatchesThePapersZeroPatternAndMagnitudes) {
  const EffectivenessMatrix ours =
      effectiveness_matrix(x500(), {.lateral_drag = LateralDragTorque::kExclude});
  const EffectivenessMatrix paper = paper_b_without_longitudinal();
  for (int row = 0; row < 6; ++row) {
    for (int col = 0; col < 8; ++col) {
      SCOPED_TRACE(::testing::Message() << "row " << row << " col " << col);
      if (paper(row, col) == 0.0) {
        EXPECT_NEAR(ours(row, col), 0.0, 1e-15);
      } else {
        EXPECT_NEAR(std::abs(ours(row, col)), std::abs(paper(row, col)), 1e-9);
      }
    }
  }
}

TEST(EffectivenessPaper, WithoutLateralDragDiffersFromThePaperOnlyByRowSigns) {
  const EffectivenessMatrix ours =
      effectiveness_matrix(x500(), {.lateral_drag = LateralDragTorque::kExclude});
  Eigen::Matrix<double, 6, 1> row_signs;
  row_signs << 1, -1, -1, -1, 1, -1;
  const EffectivenessMatrix expected = row_signs.asDiagonal() * paper_b_without_longitudinal();
  EXPECT_LT((ours - expected).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(EffectivenessPaper, LateralDragAddsRollAndPitchToEachLateralColumnOnly) {
  const EffectivenessMatrix with =
      effectiveness_matrix(x500(), {.lateral_drag = LateralDragTorque::kInclude});
  const EffectivenessMatrix without =
      effectiveness_matrix(x500(), {.lateral_drag = LateralDragTorque::kExclude});
  const EffectivenessMatrix extra = with - without;
  const double magnitude = kKq * kKx;  // 0.011314 N*m per N of lateral force
  const double expected_signs[4][2] = {{1, -1}, {-1, 1}, {1, 1}, {-1, -1}};
  int non_zeros = 0;
  for (int row = 0; row < 6; ++row) {
    for (int col = 0; col < 8; ++col) {
      if (std::abs(extra(row, col)) > 1e-15) ++non_zeros;
    }
  }
  EXPECT_EQ(non_zeros, 8);
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(::testing::Message() << "rotor " << i + 1);
    EXPECT_NEAR(extra(0, lateral_index(i)), expected_signs[i][0] * magnitude, 1e-9);
    EXPECT_NEAR(extra(1, lateral_index(i)), expected_signs[i][1] * magnitude, 1e-9);
  }
}

}  // namespace
}  // namespace omni::model
