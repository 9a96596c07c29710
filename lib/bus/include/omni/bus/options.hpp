#ifndef OMNI_BUS_OPTIONS_HPP
#define OMNI_BUS_OPTIONS_HPP

#include <cstdint>
#include <string>
#include <string_view>

#include "omni/bus/qos.hpp"

namespace omni::bus {

enum class Backend : std::uint8_t { kFastDds, kCycloneDds };

std::string_view to_string(Backend backend);
// Accepts "fastdds" and "cyclonedds"; returns false on anything else.
bool parse_backend(std::string_view text, Backend& out);

struct NodeOptions {
  Backend backend = Backend::kFastDds;
  int domain = 0;
  QosProfile profile = QosProfile::kRealtime;
  // Directory holding fastdds-host.xml and cyclonedds-host.xml. Empty: the
  // installed deploy/dds, else the source tree's. FASTRTPS_DEFAULT_PROFILES_FILE
  // and CYCLONEDDS_URI, when set, win over both, as each vendor documents.
  std::string profile_dir;
  // kInline saves a thread hop per message (see executor.hpp); kSpinThread
  // keeps every callback on the spinning thread.
  bool inline_dispatch = true;
  // Reliable readers keep at least this many samples (0: the topic's depth). A recorder sets
  // it so that a stall of its own (a slow disk) loses nothing of a lockstep run.
  std::uint32_t min_reader_depth = 0;
  // Readers take all a writer offers (Qos::for_recorder): a recorder that joins a running graph
  // is sent the lockstep writers' history rather than positioned past it, and reads reliably
  // the hops the pipeline reads best effort.
  bool late_joiner_history = false;
};

// OMNI_DDS, OMNI_DOMAIN and OMNI_QOS_PROFILE over the defaults. Throws
// std::invalid_argument naming the variable when a value is not understood.
NodeOptions options_from_env();

inline constexpr int kMaxDomainId = 232;  // RTPS port mapping limit with the default gains

}  // namespace omni::bus

#endif  // OMNI_BUS_OPTIONS_HPP
