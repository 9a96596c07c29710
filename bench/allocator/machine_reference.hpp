#ifndef OMNI_BENCH_ALLOCATOR_MACHINE_REFERENCE_HPP
#define OMNI_BENCH_ALLOCATOR_MACHINE_REFERENCE_HPP

// What the machine itself does to a call's tail, measured in the same run as the allocators:
// a p99.9 above a goal means little until it is set beside the p99.9 that a computation of the
// same length with no data, no branches and no memory traffic gets here.
//
//   interruptions   a loop that only reads the clock; every gap longer than the threshold is
//                   time the thread did not run (interrupts, the hypervisor, other tasks)
//   fixed_work      a dependent chain of multiply-adds calibrated to a given length, timed
//                   exactly as the allocators are (call_timing.hpp)
//
// A call of length L meets about rate * L interruptions, so once rate * L exceeds 0.001 its
// p99.9 is L plus a typical interruption, whatever the call computes.

#include <vector>

#include "call_timing.hpp"

namespace omni::bench {

struct Interruptions {
  double seconds;
  double per_second;  // gaps longer than the threshold
  double p50_ns;      // their lengths
  double p99_ns;
  double stolen;  // share of the scan's wall time spent in them
};

Interruptions scan_interruptions(double seconds, double threshold_ns);

struct FixedWork {
  double length_ns;  // what the chain was calibrated to (its best-of-3 p50 comes out near it)
  Timing timing;
};

// One FixedWork per length, `samples` calls each.
std::vector<FixedWork> time_fixed_work(const std::vector<double>& lengths_ns, int samples);

}  // namespace omni::bench

#endif
