#pragma once
#include "omni/model/yaml_document.hpp"
