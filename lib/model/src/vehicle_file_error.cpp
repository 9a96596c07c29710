#include "omni/model/vehicle_file_error.hpp"

#include <utility>

namespace omni::model {
namespace {

std::string compose_message(const std::string& file, const std::string& field,
                            const std::string& reason) {
  return field.empty() ? file + ": " + reason : file + ": " + field + ": " + reason;
}

}  // namespace

VehicleFileError::VehicleFileError(std::string file, std::string field, std::string reason)
    : std::runtime_error(compose_message(file, field, reason)),
      file_(std::move(file)),
      field_(std::move(field)),
      reason_(std::move(reason)) {}

}  // namespace omni::model
