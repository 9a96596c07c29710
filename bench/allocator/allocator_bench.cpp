// Time per allocation of each allocator, and the share of attainable wrenches each reproduces.
// Prints JSON. Usage: omni-bench-allocator [vehicle-file] [samples]
//
// Workloads:
//   near_hover   hover plus small random torques and forces: the unsaturated flight case
//   attainable   B u for random u inside the constrained allocator's constraint model
//   saturating   random wrenches up to several times the vehicle's authority
// Each call is timed on its own, first pass and best of 3 (call_timing.hpp). "machine" is the
// same run's reference for the tails: how often this machine interrupts a thread, and what
// percentiles a computation of fixed length gets here (machine_reference.hpp).
// No allocator keeps state between calls that changes its work (the constrained ones always
// start from the same point), so the three passes do the same computation.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "call_timing.hpp"
#include "machine_reference.hpp"
#include "omni/allocator/allocation_model.hpp"
#include "omni/allocator/allocator_registry.hpp"
#include "omni/allocator/constrained_allocator.hpp"
#include "omni/model/physical_constants.hpp"
#include "omni/model/vehicle.hpp"

namespace {
using namespace omni;
using allocator::AllocationModel;

// The machine reference (machine_reference.hpp): a clock-only loop's gaps above this count as
// interruptions, and these lengths of fixed work bracket the allocators' calls.
constexpr double kGapThresholdNs = 2000.0;
const std::vector<double> kFixedWorkNs = {250, 500, 1000, 2000, 4000, 8000, 16000};

std::vector<model::WrenchVector> near_hover(const AllocationModel& m, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  std::vector<model::WrenchVector> out;
  for (int k = 0; k < n; ++k) {
    model::WrenchVector v;
    v << 0.3 * d(rng), 0.3 * d(rng), 0.05 * d(rng), 3 * d(rng), 3 * d(rng),
        -m.mass_kg() * model::kStandardGravity_m_s2 + 3 * d(rng);
    out.push_back(v);
  }
  return out;
}

std::vector<model::WrenchVector> attainable(const AllocationModel& m, double chord_loss, int n,
                                            std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<model::WrenchVector> out;
  for (int k = 0; k < n; ++k) {
    allocator::RotorSetpoints r;
    r.rotor_count = m.rotor_count();
    for (int i = 0; i < m.rotor_count(); ++i) {
      const auto& lim = m.limits(i);
      const double beta = lim.tilt_min_rad + (lim.tilt_max_rad - lim.tilt_min_rad) * unit(rng);
      const double lo = lim.thrust_min_n / std::cos(beta);
      const double hi = lim.thrust_max_n * (1.0 - chord_loss);
      r.tilt_rad[static_cast<std::size_t>(i)] = beta;
      r.thrust_n[static_cast<std::size_t>(i)] = lo + (hi - lo) * unit(rng);
    }
    out.push_back(m.wrench(r));
  }
  return out;
}

std::vector<model::WrenchVector> saturating(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  std::vector<model::WrenchVector> out;
  for (int k = 0; k < n; ++k) {
    model::WrenchVector v;
    v << 15 * d(rng), 15 * d(rng), 5 * d(rng), 80 * d(rng), 80 * d(rng), -40 + 60 * d(rng);
    out.push_back(v);
  }
  return out;
}

bench::Timing time_allocator(allocator::Allocator& a, const std::vector<model::WrenchVector>& ws) {
  allocator::RotorSetpoints r;
  return bench::time_calls(ws.size(), [&](std::size_t k) { a.allocate(ws[k], r); });
}

void print_percentiles(const bench::Timing& t) {
  const bench::Percentiles& f = t.first;
  const bench::Percentiles& b = t.best_of_3;
  std::printf(
      "{\"p50\": %.0f, \"p99\": %.0f, \"p99.9\": %.0f, \"max\": %.0f, "
      "\"best_of_3\": {\"p50\": %.0f, \"p99.9\": %.0f, \"max\": %.0f}}",
      f.p50, f.p99, f.p999, f.max, b.p50, b.p999, b.max);
}

double coverage(allocator::Allocator& a, const AllocationModel& m,
                const std::vector<model::WrenchVector>& ws) {
  int hit = 0;
  allocator::RotorSetpoints r;
  for (const auto& w : ws) {
    a.allocate(w, r);
    const double rel = (m.wrench(r) - w).norm() / w.norm();
    hit += rel <= 0.01;
  }
  return static_cast<double>(hit) / static_cast<double>(ws.size());
}
}  // namespace

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : OMNI_DEFAULT_VEHICLE;
  const int samples = argc > 2 ? std::atoi(argv[2]) : 100000;
  const model::VehicleSpec vehicle = model::load_vehicle_file(file);
  const AllocationModel m(vehicle);
  std::mt19937 rng(42);
  const double chord_loss =
      allocator::ConstrainedAllocator(m, allocator::ConstrainedAllocator::Tilt::kFree)
          .chord_thrust_loss();
  const std::vector<std::pair<const char*, std::vector<model::WrenchVector>>> loads = {
      {"near_hover", near_hover(m, samples, rng)},
      {"attainable", attainable(m, chord_loss, samples, rng)},
      {"saturating", saturating(samples, rng)}};

  const bench::Interruptions gaps = bench::scan_interruptions(1.0, kGapThresholdNs);
  std::printf("{\"vehicle\": \"%s\", \"samples\": %d, \"allocators\": {", vehicle.name.c_str(),
              samples);
  bool first = true;
  for (std::string_view name : allocator::kAllocatorNames) {
    auto a = allocator::make_allocator(name, m);
    std::printf("%s\n  \"%.*s\": {", first ? "" : ",", static_cast<int>(name.size()), name.data());
    first = false;
    for (const auto& [load, ws] : loads) {
      std::printf("\"%s_ns\": ", load);
      print_percentiles(time_allocator(*a, ws));
      std::printf(", ");
    }
    std::printf("\"attainable_coverage_1pct\": %.4f}", coverage(*a, m, loads[1].second));
  }
  std::printf(
      "\n},\n\"machine\": {\"interruptions\": {\"threshold_ns\": %.0f, \"seconds\": %.2f, "
      "\"per_second\": %.0f, \"p50_ns\": %.0f, \"p99_ns\": %.0f, \"stolen\": %.4f}, "
      "\"fixed_work_ns\": {",
      kGapThresholdNs, gaps.seconds, gaps.per_second, gaps.p50_ns, gaps.p99_ns, gaps.stolen);
  first = true;
  for (const bench::FixedWork& w : bench::time_fixed_work(kFixedWorkNs, samples)) {
    std::printf("%s\n  \"%.0f\": ", first ? "" : ",", w.length_ns);
    first = false;
    print_percentiles(w.timing);
  }
  std::printf("\n}}}\n");
  return 0;
}
