#ifndef OMNI_RUNTIME_DATA_PATH_HPP
#define OMNI_RUNTIME_DATA_PATH_HPP

#include <string>
#include <string_view>

namespace omni::runtime {

// A file under deploy/ (vehicles/, missions/, dds/ ...): from the installed
// share/omnirotor when it is there, else from the source tree this binary was
// built from, so a build runs without installing.
std::string data_path(std::string_view relative);

}  // namespace omni::runtime

#endif
