#ifndef OMNI_HAL_SIM_IMU_PUBLICATIONS_HPP
#define OMNI_HAL_SIM_IMU_PUBLICATIONS_HPP

// When each recent imu went out, by its stamp, so that in real time the pipeline's latency is
// measured from the imu's publication to the actuator_command answering it (origin_ns names
// the imu). The stamp itself is the step's grid time: a step timer that wakes late publishes
// an imu already that old, and timing from the stamp would count the HAL's own lateness as
// the pipeline's.
//
// Fixed capacity, no allocation: a command answers one of the last few imus or is too late
// to time anyway.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace omni::hal_sim {

class ImuPublications {
 public:
  static constexpr std::size_t kCapacity = 64;

  void record(std::uint64_t stamp_ns, std::uint64_t published_ns);
  // When the imu of this stamp was published, if it is among the last kCapacity.
  std::optional<std::uint64_t> published_at(std::uint64_t stamp_ns) const;

 private:
  struct Entry {
    std::uint64_t stamp_ns = 0;
    std::uint64_t published_ns = 0;
    bool used = false;
  };
  std::array<Entry, kCapacity> entries_{};
  std::size_t next_ = 0;
};

}  // namespace omni::hal_sim

#endif
