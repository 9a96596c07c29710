#ifndef OMNI_MSG_SCHEMA_HPP
#define OMNI_MSG_SCHEMA_HPP

namespace omni::msg {

// First 16 hex digits of the SHA-256 of the IDL this binary was built from.
// Services put it in `health`, and the controller refuses to arm when the
// graph disagrees (DESIGN.md §3, schema drift).
const char* schema_hash();

}  // namespace omni::msg

#endif  // OMNI_MSG_SCHEMA_HPP
