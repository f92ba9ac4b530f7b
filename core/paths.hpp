#pragma once
// Where gaitlab finds the data it ships: the robot files, the gait presets and spaces, the
// reference tables (data/reference/) and the plot tool, laid out as in the repository. One
// root holds them all, found once per process, first match wins:
//   1. the environment variable GAITLAB_DATA (an error when it holds no gaitlab data),
//   2. ../share/gaitlab next to the running executable (an installed `gaitlab`, `cmake --install`),
//   3. the source tree, fixed at configure time (a build-tree binary, the tests).
// Only core/paths.cpp knows the source tree's location, so only it depends on where the tree is.
#include <string>

namespace gaitlab {

// The data root, how it was found, for `gaitlab info` and error messages.
struct DataRoot {
  std::string dir;       // without a trailing slash
  std::string found_by;  // "GAITLAB_DATA", "next to the executable" or "source tree"
};

// The file whose presence marks a folder as a data root.
inline constexpr const char* kDataMarker = "robots/steve/steve.urdf";

// The rule above as a pure function: `env` is GAITLAB_DATA's value (nullptr or empty: unset),
// `executable` the running program's path (empty: unknown). InputError naming GAITLAB_DATA when
// it is set to a folder without kDataMarker.
DataRoot find_data_root(const char* env, const std::string& executable,
                        const std::string& source_tree);

// find_data_root for this process (GAITLAB_DATA, /proc/self/exe, the configured source tree),
// computed on first use.
const DataRoot& data_root();

// data_root().dir; the name is older than the install and still reads "the tree's layout".
const std::string& source_dir();
// source_dir() + "/" + relative, e.g. source_path("robots/steve/steve.urdf").
std::string source_path(const std::string& relative);

}  // namespace gaitlab
