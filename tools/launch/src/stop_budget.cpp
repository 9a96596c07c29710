#include "omni/launch/stop_budget.hpp"

namespace omni::launch {

std::chrono::milliseconds stop_budget(const GraphSpec& graph) {
  // A killed process is reaped within a few 20 ms pumps; a second each is far more than that.
  constexpr double kReapS = 1.0;
  constexpr double kLauncherS = 5.0;  // its own exit: logs, the ready file
  double s = kLauncherS;
  for (const auto& svc : graph.services) s += svc.stop_timeout_s + kReapS;
  return std::chrono::milliseconds(static_cast<long>(s * 1e3));
}

}  // namespace omni::launch
