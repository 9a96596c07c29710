#include "body_parser.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace omni::model::detail {
namespace {

bool is_row_list(const YAML::Node& node) {
  return node.IsSequence() && node.size() == 3 && node[0].IsSequence();
}

void require_symmetric(const FieldReader& reader, const Eigen::Matrix3d& matrix,
                       const std::string& field) {
  const double tolerance = 1e-9 * matrix.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < 3; ++i) {
    for (Eigen::Index j = i + 1; j < 3; ++j) {
      if (std::abs(matrix(i, j) - matrix(j, i)) > tolerance) {
        reader.fail(field, "must be symmetric, but row " + std::to_string(i) + " column " +
                               std::to_string(j) + " is " + format_number(matrix(i, j)) +
                               " and row " + std::to_string(j) + " column " + std::to_string(i) +
                               " is " + format_number(matrix(j, i)));
      }
    }
  }
}

Eigen::Matrix3d read_inertia_components(const FieldReader& reader, const YAML::Node& node,
                                        const std::string& field) {
  reader.expect_map(node, field, {"xx", "yy", "zz", "xy", "xz", "yz"});
  auto diagonal = [&](const char* key) {
    return reader.number_in(reader.required(node, key, field), child_field(field, key),
                            Range::positive());
  };
  auto product = [&](const char* key) {
    const YAML::Node value = node[key];
    return value.IsDefined() ? reader.number(value, child_field(field, key)) : 0.0;
  };
  const double xx = diagonal("xx");
  const double yy = diagonal("yy");
  const double zz = diagonal("zz");
  const double xy = product("xy");
  const double xz = product("xz");
  const double yz = product("yz");
  Eigen::Matrix3d inertia;
  inertia << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return inertia;
}

}  // namespace

Eigen::Matrix3d parse_inertia(const FieldReader& reader, const YAML::Node& node,
                              const std::string& field) {
  Eigen::Matrix3d inertia;
  if (node.IsMap()) {
    inertia = read_inertia_components(reader, node, field);
  } else if (is_row_list(node)) {
    inertia = reader.matrix3_rows(node, field);
    require_symmetric(reader, inertia, field);
  } else {
    reader.fail(field, "must be a map {xx, yy, zz, xy, xz, yz} or a list of 3 rows, got " +
                           describe_node(node));
  }

  if (Eigen::LLT<Eigen::Matrix3d>(inertia).info() != Eigen::Success) {
    const Eigen::Vector3d eigenvalues =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia, Eigen::EigenvaluesOnly)
            .eigenvalues();
    reader.fail(field, "must be positive definite, its principal moments are " +
                           format_vector(eigenvalues));
  }
  // Any real mass distribution has I_a <= I_b + I_c; a violation is nearly always a typo.
  const Eigen::Vector3d moments =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia, Eigen::EigenvaluesOnly)
          .eigenvalues();  // ascending
  if (moments[2] > (moments[0] + moments[1]) * (1.0 + 1e-6)) {
    reader.fail(field, "principal moments " + format_vector(moments) +
                           " break the triangle inequality (largest <= sum of the other two),"
                           " which no rigid body does");
  }
  return inertia;
}

Eigen::Matrix3d parse_drag(const FieldReader& reader, const YAML::Node& node,
                           const std::string& field) {
  if (is_row_list(node)) {
    const Eigen::Matrix3d drag = reader.matrix3_rows(node, field);
    const Eigen::Matrix3d symmetric = 0.5 * (drag + drag.transpose());
    const Eigen::Vector3d eigenvalues =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(symmetric, Eigen::EigenvaluesOnly)
            .eigenvalues();
    if (eigenvalues[0] < -1e-12 * drag.cwiseAbs().maxCoeff()) {
      reader.fail(field, "would feed energy in: the eigenvalues of its symmetric part " +
                             format_vector(eigenvalues) + " must all be >= 0");
    }
    return drag;
  }
  if (!node.IsSequence() || node.size() != 3) {
    reader.fail(field, "must be a list of 3 numbers (the diagonal) or of 3 rows, got " +
                           describe_node(node));
  }
  Eigen::Vector3d diagonal;
  for (std::size_t i = 0; i < 3; ++i) {
    diagonal[static_cast<Eigen::Index>(i)] =
        reader.number_in(node[i], element_field(field, i), Range::non_negative());
  }
  return diagonal.asDiagonal();
}

}  // namespace omni::model::detail
