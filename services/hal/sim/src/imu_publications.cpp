#include "omni/hal_sim/imu_publications.hpp"

namespace omni::hal_sim {

void ImuPublications::record(std::uint64_t stamp_ns, std::uint64_t published_ns) {
  entries_[next_] = {stamp_ns, published_ns, true};
  next_ = (next_ + 1) % kCapacity;
}

std::optional<std::uint64_t> ImuPublications::published_at(std::uint64_t stamp_ns) const {
  // Newest first: a command normally answers the imu just sent.
  for (std::size_t k = 1; k <= kCapacity; ++k) {
    const Entry& e = entries_[(next_ + kCapacity - k) % kCapacity];
    if (!e.used) break;
    if (e.stamp_ns == stamp_ns) return e.published_ns;
  }
  return std::nullopt;
}

}  // namespace omni::hal_sim
