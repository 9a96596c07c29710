#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "omni/model/vehicle.hpp"

namespace omni::model::testing {

inline std::filesystem::path source_path(const std::string& relative) {
  return std::filesystem::path(OMNI_SOURCE_DIR) / relative;
}

// The VehicleFileError that `load` throws, or nothing when it returns normally.
inline std::optional<VehicleFileError> vehicle_error(const std::function<void()>& load) {
  try {
    load();
  } catch (const VehicleFileError& error) {
    return error;
  }
  return std::nullopt;
}

// The promise every error keeps: file() and field() as expected, what() built from them.
inline void expect_names(const VehicleFileError& error, const std::string& file,
                         const std::string& field) {
  const std::string what = error.what();
  EXPECT_EQ(error.file(), file) << what;
  EXPECT_EQ(error.field(), field) << what;
  EXPECT_EQ(what.rfind(file + ": ", 0), 0u) << what;
  if (!field.empty()) {
    EXPECT_NE(what.find(": " + field + ": "), std::string::npos) << what;
  }
  EXPECT_FALSE(error.reason().empty()) << what;
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace omni::model::testing
