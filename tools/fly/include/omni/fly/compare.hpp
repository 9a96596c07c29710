#ifndef OMNI_FLY_COMPARE_HPP
#define OMNI_FLY_COMPARE_HPP

#include <string>
#include <vector>

namespace omni::fly {

// Prints the flights' report.json figures side by side (markdown) and draws the overlay plots
// into out_dir. Returns the process exit status: 0, or 1 when a report cannot be read.
int compare_flights(const std::vector<std::string>& flight_dirs, const std::string& out_dir);

}  // namespace omni::fly

#endif
