#include "omni/fly/plots.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>

namespace omni::fly {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Text inside a single-quoted string, each quote in it written as `quote`: gnuplot's is two
// quotes, the shell's '\''. An --out or an --allocator with a quote in it broke the script, or
// ran what followed it.
std::string quoted_inside(const std::string& text, const char* quote) {
  std::string out;
  for (char c : text) out += c == '\'' ? std::string(quote) : std::string(1, c);
  return out;
}
std::string gq(const std::string& text) {
  return quoted_inside(text, "''");
}
std::string sh(const std::string& text) {
  return quoted_inside(text, "'\\''");
}

std::string run_gnuplot(const std::string& script_path) {
  const std::string cmd = "gnuplot '" + sh(script_path) + "' 2>&1";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return "cannot run gnuplot";
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int rc = ::pclose(p);
  if (rc != 0) return "gnuplot failed: " + out;
  return {};
}

const char* kStyle =
    "set terminal pngcairo size 1200,800 noenhanced font ',10'\n"
    "set datafile separator ','\n"
    "set grid\n"
    "set key outside right\n";

}  // namespace

std::string plot_flight(const FlightRecord& r, const model::VehicleSpec& v, const std::string& dir,
                        const std::string& title) {
  if (r.truth.empty()) return "nothing recorded";
  const double t0 = static_cast<double>(r.truth.front().hdr.stamp_ns) * 1e-9;
  const auto t_of = [&](std::uint64_t ns) { return static_cast<double>(ns) * 1e-9 - t0; };
  {
    std::ofstream f(dir + "/plot_attitude.csv");
    f << "t_s,roll_deg,pitch_deg,yaw_deg,x_m,y_m,z_m\n";
    for (std::size_t i = 0; i < r.truth.size(); i += 10) {
      const auto& t = r.truth[i];
      const EulerDeg e = euler_deg(t.attitude_wxyz);
      f << fmt::format("{:.3f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f}\n", t_of(t.hdr.stamp_ns),
                       e.roll, e.pitch, e.yaw, t.position_ned_m[0], t.position_ned_m[1],
                       t.position_ned_m[2]);
    }
  }
  {
    std::ofstream f(dir + "/plot_reference.csv");
    f << "t_s,x_m,y_m,z_m\n";
    for (std::size_t i = 0; i < r.reference.size(); i += 10) {
      const auto& p = r.reference[i];
      f << fmt::format("{:.3f},{:.4f},{:.4f},{:.4f}\n", t_of(p.hdr.origin_ns), p.position_ned_m[0],
                       p.position_ned_m[1], p.position_ned_m[2]);
    }
  }
  const std::size_t n = v.rotors.size();
  {
    std::ofstream f(dir + "/plot_actuators.csv");
    f << "t_s";
    for (std::size_t i = 0; i < n; ++i) f << ",speed_norm_" << i + 1;
    for (std::size_t i = 0; i < n; ++i) f << ",tilt_deg_" << i + 1;
    f << "\n";
    for (std::size_t k = 0; k < r.actuator.size(); k += 10) {
      const auto& c = r.actuator[k];
      f << fmt::format("{:.3f}", t_of(c.hdr.origin_ns));
      for (std::size_t i = 0; i < n; ++i) {
        const double max_speed =
            std::sqrt(v.rotors[i].thrust_max_n / v.rotors[i].k_T_n_per_rad2_s2);
        f << fmt::format(",{:.4f}", c.speed_rad_s[i] / max_speed);
      }
      for (std::size_t i = 0; i < n; ++i) f << fmt::format(",{:.3f}", c.tilt_rad[i] * kRadToDeg);
      f << "\n";
    }
  }
  const std::string gp = dir + "/plots.gp";
  {
    std::ofstream f(gp);
    f << kStyle << "cd '" << gq(dir) << "'\n";
    f << "set output 'attitude.png'\nset title '" << gq(title) << ": attitude'\n"
      << "set xlabel 'time (s)'\nset ylabel 'angle (deg)'\n"
      << "plot 'plot_attitude.csv' every ::1 using 1:2 with lines title 'roll', "
         "'' every ::1 using 1:3 with lines title 'pitch', "
         "'' every ::1 using 1:4 with lines title 'yaw'\n";
    f << "set output 'actuators.png'\nset multiplot layout 2,1 title '" << gq(title)
      << ": actuator inputs'\nset ylabel 'rotor speed / max'\nplot ";
    for (std::size_t i = 0; i < n; ++i) {
      f << (i ? ", " : "") << "'plot_actuators.csv' every ::1 using 1:" << i + 2
        << " with lines title 'rotor " << i + 1 << "'";
    }
    f << "\nset ylabel 'tilt (deg)'\nplot ";
    for (std::size_t i = 0; i < n; ++i) {
      f << (i ? ", " : "") << "'plot_actuators.csv' every ::1 using 1:" << n + i + 2
        << " with lines title 'rotor " << i + 1 << "'";
    }
    f << "\nunset multiplot\n";
    f << "set output 'track.png'\nset title '" << gq(title) << ": XY track'\nset size ratio -1\n"
      << "set xlabel 'east (m)'\nset ylabel 'north (m)'\n"
      << "plot 'plot_reference.csv' every ::1 using 3:2 with lines dt 2 lw 2 title 'reference', "
         "'plot_attitude.csv' every ::1 using 6:5 with lines title 'true'\n";
  }
  return run_gnuplot(gp);
}

std::string plot_comparison(const std::vector<std::string>& dirs,
                            const std::vector<std::string>& labels, const std::string& dir) {
  const std::string gp = dir + "/compare.gp";
  std::ofstream f(gp);
  f << kStyle << "set xlabel 'time (s)'\n";
  const auto overlay = [&](const char* png, const char* title, const char* ylabel, int col) {
    f << "set output '" << gq(dir) << "/" << png << "'\nset title '" << title << "'\nset ylabel '"
      << ylabel << "'\nplot ";
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      f << (i ? ", " : "") << "'" << gq(dirs[i]) << "/plot_attitude.csv' every ::1 using 1:" << col
        << " with lines title '" << gq(labels[i]) << "'";
    }
    f << "\n";
  };
  overlay("compare_roll.png", "roll during the square", "roll (deg)", 2);
  overlay("compare_pitch.png", "pitch during the square", "pitch (deg)", 3);
  f << "set output '" << gq(dir) << "/compare_track.png'\nset title 'XY track'\nset size ratio -1\n"
    << "set xlabel 'east (m)'\nset ylabel 'north (m)'\nplot '" << gq(dirs[0])
    << "/plot_reference.csv' every ::1 using 3:2 with lines dt 2 lw 2 title 'reference'";
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    f << ", '" << gq(dirs[i]) << "/plot_attitude.csv' every ::1 using 6:5 with lines title '"
      << gq(labels[i]) << "'";
  }
  f << "\n";
  f.close();
  return run_gnuplot(gp);
}

}  // namespace omni::fly
