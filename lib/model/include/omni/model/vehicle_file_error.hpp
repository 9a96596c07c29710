#pragma once

#include <stdexcept>
#include <string>

namespace omni::model {

// Why a vehicle file was rejected, precise enough to fix the file without reading the loader:
// what() is "<file>: <field>: <reason>", for example
//   "x500.yaml: rotors[2].tilt_max_deg: must be within [0, 90], got 120".
// field() is the path of the offending key as written in the file (map keys joined by '.',
// list positions as [i], 0-based). It is empty when the error concerns the file as a whole
// (it cannot be read, or is not YAML); what() is then "<file>: <reason>".
class VehicleFileError : public std::runtime_error {
 public:
  VehicleFileError(std::string file, std::string field, std::string reason);

  const std::string& file() const noexcept { return file_; }
  const std::string& field() const noexcept { return field_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string file_;
  std::string field_;
  std::string reason_;
};

}  // namespace omni::model
