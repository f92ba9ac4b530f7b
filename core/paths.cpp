#include "core/paths.hpp"

#include "gaitlab_config.hpp"  // generated: GAITLAB_SOURCE_DIR

namespace gaitlab {

const std::string& source_dir() {
  static const std::string dir = GAITLAB_SOURCE_DIR;
  return dir;
}

std::string source_path(const std::string& relative) {
  return source_dir() + "/" + relative;
}

}  // namespace gaitlab
