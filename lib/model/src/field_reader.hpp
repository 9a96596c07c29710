#pragma once
// Kept so the parsers in this folder include it as before; it is public for other config files.
#include "omni/model/field_reader.hpp"
