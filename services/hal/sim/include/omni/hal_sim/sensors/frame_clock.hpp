#pragma once

// Decides, from the caller's step times, when a sensor running at its own rate takes a sample.
//
// Samples sit on the fixed grid k / rate_hz of sim time (k = slot index, from t = 0), so every
// model shares one time base and a run is independent of when the model was created. A sample
// is taken at the first call whose time has reached its slot; the caller's step therefore
// quantises the sample times (with 1 ms steps, 120 Hz frames come 8 or 9 ms apart and average
// exactly 120 Hz). A caller stepping slower than the rate gets at most one sample per call: the
// slots it stepped over are skipped (and show as gaps in the slot index), never bunched up.
// Times must not go backwards.

#include <cstdint>

namespace omni::hal_sim {

class FrameClock {
 public:
  explicit FrameClock(double rate_hz);

  // True when a sample is due at t_s; slot is then the grid slot it belongs to (the latest one
  // reached by t_s).
  bool due(double t_s, std::int64_t& slot);

  double rate_hz() const { return rate_hz_; }
  double period_s() const { return 1.0 / rate_hz_; }

 private:
  double rate_hz_;
  std::int64_t next_slot_ = 0;
  bool started_ = false;
};

}  // namespace omni::hal_sim
