#ifndef OMNI_FLY_PLOTS_HPP
#define OMNI_FLY_PLOTS_HPP

#include <string>
#include <vector>

#include "omni/fly/flight_metrics.hpp"
#include "omni/model/vehicle.hpp"

namespace omni::fly {

// The paper's figures for one flight, as PNGs in `dir` drawn by gnuplot: attitude.png (roll,
// pitch, yaw against time), actuators.png (normalised rotor speed and tilt per rotor) and
// track.png (XY track against the reference). The plotted series are written first as plain
// CSVs (plot_*.csv) so the figures can be redrawn. Returns an empty string, or why not.
std::string plot_flight(const FlightRecord& record, const model::VehicleSpec& vehicle,
                        const std::string& dir, const std::string& title);

// Overlays of several flights' plot_*.csv (e.g. conventional and omni) into `dir`.
std::string plot_comparison(const std::vector<std::string>& flight_dirs,
                            const std::vector<std::string>& labels, const std::string& dir);

}  // namespace omni::fly

#endif
