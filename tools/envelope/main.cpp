// omni-envelope: the attainable lateral acceleration at level attitude and hover, per direction
// and per allocator, from a vehicle file. Prints a table (or JSON with --json) and writes a
// polar PNG with gnuplot.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "envelope_plot.hpp"
#include "omni/allocator/allocation_model.hpp"
#include "omni/allocator/allocator_registry.hpp"
#include "omni/allocator/lateral_envelope.hpp"
#include "omni/model/vehicle.hpp"

int main(int argc, char** argv) {
  using namespace omni;
  CLI::App app("Attainable lateral acceleration at level hover, per allocator");
  std::string vehicle_file = std::string(OMNI_DEFAULT_VEHICLE);
  std::string png = "envelope.png";
  bool json = false;
  app.add_option("--vehicle", vehicle_file, "Vehicle file")->capture_default_str();
  app.add_option("--png", png, "Polar plot to write; empty for none")->capture_default_str();
  app.add_flag("--json", json,
               "Print {\"<allocator>\": [{\"direction_deg\": d, \"accel_m_s2\": a}, ...]} only");
  CLI11_PARSE(app, argc, argv);

  try {
    const model::VehicleSpec vehicle = model::load_vehicle_file(vehicle_file);
    const allocator::AllocationModel model(vehicle);
    std::vector<envelope::Curve> curves;
    for (std::string_view name : allocator::kAllocatorNames) {
      auto alloc = allocator::make_allocator(name, model);
      envelope::Curve c{std::string(name), {}};
      for (int d = 0; d < 360; ++d) {
        c.accel_m_s2.push_back(
            allocator::attainable_lateral_accel_m_s2(*alloc, model, d * std::numbers::pi / 180.0));
      }
      curves.push_back(std::move(c));
    }

    if (json) {
      std::string out = "{";
      for (std::size_t i = 0; i < curves.size(); ++i) {
        out += fmt::format("{}\"{}\": [", i ? ", " : "", curves[i].allocator);
        for (int d = 0; d < 360; ++d) {
          out += fmt::format("{}{{\"direction_deg\": {}, \"accel_m_s2\": {:.6f}}}", d ? ", " : "",
                             d, curves[i].accel_m_s2[static_cast<std::size_t>(d)]);
        }
        out += "]";
      }
      std::cout << out << "}\n";
    } else {
      std::cout << fmt::format("{}: attainable lateral acceleration at level hover, m/s^2\n",
                               vehicle.name);
      std::cout << fmt::format("{:>8}", "dir deg");
      for (const auto& c : curves) std::cout << fmt::format(" {:>15}", c.allocator);
      std::cout << "\n";
      for (int d = 0; d < 360; d += 15) {
        std::cout << fmt::format("{:>8}", d);
        for (const auto& c : curves) {
          std::cout << fmt::format(" {:>15.3f}", c.accel_m_s2[static_cast<std::size_t>(d)]);
        }
        std::cout << "\n";
      }
      for (const char* what : {"min", "max"}) {
        std::cout << fmt::format("{:>8}", what);
        for (const auto& c : curves) {
          const auto [lo, hi] = std::minmax_element(c.accel_m_s2.begin(), c.accel_m_s2.end());
          std::cout << fmt::format(" {:>15.3f}", what[1] == 'i' ? *lo : *hi);
        }
        std::cout << "\n";
      }
    }
    if (!png.empty()) {
      envelope::write_polar_png(curves, vehicle.name, png);
      if (!json) std::cout << "wrote " << png << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "omni-envelope: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
