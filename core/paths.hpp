#pragma once
// Where gaitlab finds the data it ships: the robot files, the gait presets and spaces, the
// reference tables (results/reference/) and the tools. Everything lives in the repository; no
// path leads outside it. The root is fixed at configure time (core/paths.cpp), so only one
// translation unit depends on where the tree is.
#include <string>

namespace gaitlab {

// The repository root, without a trailing slash.
const std::string& source_dir();
// source_dir() + "/" + relative, e.g. source_path("robots/steve/steve.urdf").
std::string source_path(const std::string& relative);

}  // namespace gaitlab
