#pragma once

// A force and a torque in the body frame, and the 6-vector v = [tau; f] the effectiveness
// matrix maps to (DESIGN §6). A torque is only meaningful with the point it is taken about:
// every Wrench in omni::model is about the body origin (the point rotor positions are measured
// from) unless its name says otherwise; about_point() moves it.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace omni::model {

// v = [tau_x, tau_y, tau_z, f_x, f_y, f_z], the paper's order.
using WrenchVector = Eigen::Matrix<double, 6, 1>;

struct Wrench {
  Eigen::Vector3d force_frd_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_frd_nm = Eigen::Vector3d::Zero();

  WrenchVector as_vector() const {
    WrenchVector v;
    v << torque_frd_nm, force_frd_n;
    return v;
  }

  static Wrench from_vector(const WrenchVector& v) { return Wrench{v.tail<3>(), v.head<3>()}; }

  // The same wrench with its torque taken about point_frd_m instead: tau_p = tau - p x f.
  Wrench about_point(const Eigen::Vector3d& point_frd_m) const {
    return Wrench{force_frd_n, torque_frd_nm - point_frd_m.cross(force_frd_n)};
  }
};

}  // namespace omni::model
