#include "envelope_plot.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace omni::envelope {

void write_polar_png(const std::vector<Curve>& curves, const std::string& vehicle,
                     const std::string& png_path) {
  const std::filesystem::path data =
      std::filesystem::temp_directory_path() / fmt::format("omni-envelope-{}.dat", ::getpid());
  {
    std::ofstream out(data);
    for (const Curve& c : curves) {
      out << "# " << c.allocator << "\n";
      for (std::size_t d = 0; d <= c.accel_m_s2.size(); ++d) {
        // Close each curve by repeating its first point.
        out << d << " " << c.accel_m_s2[d % c.accel_m_s2.size()] << "\n";
      }
      out << "\n\n";
    }
  }
  std::string plot;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    plot += fmt::format("{}'{}' index {} using 1:2 with lines lw 2 title '{}'", i == 0 ? "" : ", ",
                        data.string(), i, curves[i].allocator);
  }
  const std::string script = fmt::format(
      "set terminal png size 800,800\n"
      "set output '{}'\n"
      "set polar\nset angles degrees\nset theta top clockwise\n"
      "set grid polar 30\nunset border\nunset xtics\nunset ytics\nset size square\n"
      "set rtics\n"
      "set title 'Attainable lateral acceleration at level hover, m/s^2 ({}; body FRD, forward "
      "up)'\n"
      "plot {}\n",
      png_path, vehicle, plot);
  FILE* gp = ::popen("gnuplot", "w");
  if (!gp) throw std::runtime_error("cannot start gnuplot (install gnuplot-nox: make deps)");
  std::fputs(script.c_str(), gp);
  const int rc = ::pclose(gp);
  std::filesystem::remove(data);
  if (rc != 0) throw std::runtime_error(fmt::format("gnuplot failed writing {}", png_path));
}

}  // namespace omni::envelope
