#pragma once

// Field checks shared by the sensor configs' validate(). Each returns "" when the value passes,
// else "<field>: <rule> (got <value>)". Messages are formatted into a stack buffer rather than
// by concatenating std::strings (GCC 12 -O2 raises a false -Werror=restrict on those).

#include <initializer_list>
#include <string>

#include <Eigen/Core>

namespace omni::hal_sim::config_checks {

std::string finite_positive(const char* field, double value);
std::string finite_non_negative(const char* field, double value);
std::string probability(const char* field, double value);
std::string finite_vector(const char* field, const Eigen::Vector3d& value);
// The first non-empty message of a list of checks, or "".
std::string first_error(std::initializer_list<std::string> results);
// printf-style, for messages the helpers above do not cover.
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

}  // namespace omni::hal_sim::config_checks
