#ifndef OMNI_ESTIMATOR_ESTIMATOR_CONFIG_FILE_HPP
#define OMNI_ESTIMATOR_ESTIMATOR_CONFIG_FILE_HPP

// The estimator's YAML settings file (deploy/estimator.yaml documents every field). Every key is
// optional and falls back to PipelineConfig's default; an unknown key, a wrong type or a value
// the filter refuses throws std::invalid_argument "<file>: <section>.<key>: <what is wrong>".

#include <string>

#include "omni/estimator/estimator_pipeline.hpp"

namespace omni::estimator {

PipelineConfig load_estimator_config(const std::string& path);

}  // namespace omni::estimator

#endif  // OMNI_ESTIMATOR_ESTIMATOR_CONFIG_FILE_HPP
