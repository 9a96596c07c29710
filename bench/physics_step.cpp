// One physics step of the simulated vehicle (lib/model SimulatorCore:
// actuators, exact rotor wrench map, RK4 rigid body, ground contact), and the
// pieces of it, for the hal-sim issue's goal of <= 2 us per step.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "omni/model/effectiveness_matrix.hpp"
#include "omni/model/physical_constants.hpp"
#include "omni/model/simulator_core.hpp"
#include "omni/model/vehicle.hpp"

namespace {

using namespace omni::model;

const VehicleSpec& vehicle(const std::string& file) {
  static const VehicleSpec x500 =
      load_vehicle_file(std::string(OMNI_SOURCE_DIR) + "/deploy/vehicles/x500-gimbal.yaml");
  static const VehicleSpec hexa =
      load_vehicle_file(std::string(OMNI_SOURCE_DIR) + "/deploy/vehicles/hexa-gimbal.yaml");
  return file == "hexa" ? hexa : x500;
}

void hovering(benchmark::State& state, const std::string& which) {
  const VehicleSpec& v = vehicle(which);
  SimulatorCore sim(v);
  const auto n = static_cast<Eigen::Index>(v.rotors.size());
  RigidBodyState start;
  start.position_ned_m = {0, 0, -2};
  const double hover = v.mass_kg * kStandardGravity_m_s2 / static_cast<double>(n);
  sim.reset(start, Eigen::VectorXd::Constant(n, hover), Eigen::VectorXd::Zero(n));
  ActuatorCommand cmd = sim.make_command();
  cmd.armed = true;
  std::int64_t k = 0;
  std::int64_t airborne = 0;
  for (auto _ : state) {
    // A slowly varying tilt, so the actuator and servo paths do work, with the
    // thrust raised to keep the vertical part: the vehicle must stay in the
    // air, or the step would be the much cheaper resting one.
    const double tilt = 0.2 * static_cast<double>((k / 500) % 2);
    cmd.tilt_rad.setConstant(tilt);
    cmd.thrust_n.setConstant(hover / (std::cos(tilt) * (1.0 - v.tilt_thrust_loss_per_rad * tilt)));
    sim.step(cmd);
    benchmark::DoNotOptimize(sim.state());
    airborne += sim.ground().on_ground ? 0 : 1;
    if (++k % 20000 == 0) {
      state.PauseTiming();
      sim.reset(start, Eigen::VectorXd::Constant(n, hover), Eigen::VectorXd::Zero(n));
      state.ResumeTiming();
    }
  }
  state.counters["airborne"] = static_cast<double>(airborne) / static_cast<double>(k);
}

void BM_SimulatorStepX500(benchmark::State& s) {
  hovering(s, "x500");
}
void BM_SimulatorStepHexa(benchmark::State& s) {
  hovering(s, "hexa");
}

void BM_RotorWrenchMapX500(benchmark::State& state) {
  const VehicleSpec& v = vehicle("x500");
  const RotorWrenchMap map(v);
  Eigen::VectorXd thrust = Eigen::VectorXd::Constant(4, 5.0);
  Eigen::VectorXd tilt = Eigen::VectorXd::Constant(4, 0.3);
  for (auto _ : state) benchmark::DoNotOptimize(map.wrench(thrust, tilt));
}

void BM_RigidBodyRk4Step(benchmark::State& state) {
  const RigidBodyDynamics dyn(RigidBodyParams::from_vehicle(vehicle("x500")));
  RigidBodyState s;
  s.angular_velocity_frd_rad_s = {0.1, -0.2, 0.3};
  const Wrench w{{0.1, 0.2, -20.0}, {0.01, 0.02, 0.03}};
  for (auto _ : state) {
    dyn.step(s, w, Disturbance{}, 1e-3);
    benchmark::DoNotOptimize(s);
  }
}

BENCHMARK(BM_SimulatorStepX500);
BENCHMARK(BM_SimulatorStepHexa);
BENCHMARK(BM_RotorWrenchMapX500);
BENCHMARK(BM_RigidBodyRk4Step);

}  // namespace

BENCHMARK_MAIN();
