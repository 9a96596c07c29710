#ifndef OMNI_BUS_TYPE_SUPPORT_HPP
#define OMNI_BUS_TYPE_SUPPORT_HPP

namespace omni::bus {

namespace fastdds {
struct TypeOps;
}
namespace cyclone {
struct TypeOps;
}

// Ties a plain message type to each backend's generated wire type. The
// definitions are generated from the IDL (cmake/idlgen.py); the backends are
// the only code that looks inside the ops.
struct TypeSupport {
  const char* type_name;  // the DDS type name, e.g. "omni::msg::Imu"
  const fastdds::TypeOps* fastdds;
  const cyclone::TypeOps* cyclone;
};

}  // namespace omni::bus

#endif  // OMNI_BUS_TYPE_SUPPORT_HPP
