#ifndef OMNI_TOOLS_ENVELOPE_PLOT_HPP
#define OMNI_TOOLS_ENVELOPE_PLOT_HPP

#include <string>
#include <vector>

namespace omni::envelope {

struct Curve {
  std::string allocator;
  std::vector<double> accel_m_s2;  // one per degree, 0..359, body FRD from +x towards +y
};

// Writes a polar PNG through gnuplot (forward up, right to the right, as seen from above).
// Throws std::runtime_error when gnuplot is missing or fails.
void write_polar_png(const std::vector<Curve>& curves, const std::string& vehicle,
                     const std::string& png_path);

}  // namespace omni::envelope

#endif
