#include "omni/fly/compare.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <iostream>

#include "omni/fly/plots.hpp"

namespace omni::fly {

int compare_flights(const std::vector<std::string>& dirs, const std::string& out_dir) {
  std::vector<YAML::Node> reports;
  std::vector<std::string> labels;
  for (const auto& d : dirs) {
    try {
      reports.push_back(YAML::LoadFile(d + "/report.json"));
      labels.push_back(reports.back()["mode"].as<std::string>() + " / " +
                       reports.back()["allocator"].as<std::string>());
    } catch (const std::exception& e) {
      std::cerr << "omni-fly: cannot read " << d << "/report.json (mode, allocator): " << e.what()
                << "\n";
      return 1;
    }
  }
  struct Row {
    const char* label;
    const char* a;
    const char* b;
  };
  const Row rows[] = {
      {"completed", "completed", nullptr},
      {"position RMS (m)", "tracking", "pos_rms_m"},
      {"position max (m)", "tracking", "pos_max_m"},
      {"max |roll| (deg)", "attitude", "max_abs_roll_deg"},
      {"max |pitch| (deg)", "attitude", "max_abs_pitch_deg"},
      {"RMS tilt (deg)", "attitude", "rms_tilt_deg"},
      {"yaw RMS (deg)", "attitude", "yaw_rms_deg"},
      {"saturated fraction", "saturated_fraction", nullptr},
      {"missed steps", "missed_steps", nullptr},
      {"sim time (s)", "sim_time_s", nullptr},
      {"realtime factor", "realtime_factor", nullptr},
      {"latency p50 (us)", "latency_us", "p50"},
  };
  std::string head = "| |", rule = "|---|";
  for (const auto& l : labels) {
    head += " " + l + " |";
    rule += "---:|";
  }
  std::cout << head << "\n" << rule << "\n";
  for (const Row& row : rows) {
    std::cout << "| " << row.label << " |";
    for (const auto& r : reports) {
      const YAML::Node v = row.b ? r[row.a][row.b] : r[row.a];
      std::cout << " " << (v ? v.as<std::string>() : "-") << " |";
    }
    std::cout << "\n";
  }
  std::filesystem::create_directories(out_dir);
  if (const std::string why = plot_comparison(dirs, labels, out_dir); !why.empty()) {
    std::cerr << "omni-fly: comparison plots: " << why << "\n";
  }
  return 0;
}

}  // namespace omni::fly
