#ifndef OMNI_BUS_TOPIC_HPP
#define OMNI_BUS_TOPIC_HPP

#include "omni/bus/qos.hpp"

namespace omni::bus {

// A topic declared once: its name, its type (the template argument) and its
// QoS under each profile. Publishers and subscribers take the declaration, so
// inside the project a type or QoS mismatch cannot be written.
template <class T>
struct Topic {
  using Type = T;
  const char* name;
  Qos realtime;
  Qos lockstep;

  constexpr const Qos& qos(QosProfile profile) const {
    return profile == QosProfile::kLockstep ? lockstep : realtime;
  }
};

}  // namespace omni::bus

#endif  // OMNI_BUS_TOPIC_HPP
