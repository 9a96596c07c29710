#ifndef OMNI_ALLOCATOR_LATERAL_ENVELOPE_HPP
#define OMNI_ALLOCATOR_LATERAL_ENVELOPE_HPP

// The attainable lateral acceleration of an allocator at level attitude and hover: the largest
// a for which the allocator's own answer to
//     v = [0, 0, 0,  m a cos(d), m a sin(d),  -m g]      (FRD, d from +x towards +y)
// reproduces v to rel_tol. Both the pseudo-inverse's unclipped set and the constrained
// allocator's polytope are convex and hold a = 0, so the attainable a form an interval and
// bisection finds its end.

#include "omni/allocator/allocation_model.hpp"
#include "omni/allocator/allocator.hpp"

namespace omni::allocator {

inline constexpr double kEnvelopeRelTol = 1e-6;

// Whether the allocator reproduces v to rel_tol (max-norm, relative to v's).
bool reproduces(Allocator& allocator, const AllocationModel& model, const model::WrenchVector& v,
                double rel_tol = kEnvelopeRelTol);

// In m/s^2, to about 1e-6 m/s^2; 0 when not even hover is reproduced.
double attainable_lateral_accel_m_s2(Allocator& allocator, const AllocationModel& model,
                                     double direction_rad, double rel_tol = kEnvelopeRelTol);

}  // namespace omni::allocator

#endif
