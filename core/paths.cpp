#include "core/paths.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "core/error.hpp"
#include "gaitlab_config.hpp"  // generated: GAITLAB_SOURCE_DIR

namespace gaitlab {

namespace fs = std::filesystem;

namespace {

bool holds_data(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / kDataMarker, ec);
}

std::string without_trailing_slash(std::string dir) {
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  return dir;
}

}  // namespace

DataRoot find_data_root(const char* env, const std::string& executable,
                        const std::string& source_tree) {
  if (env && *env) {
    if (!holds_data(env))
      throw InputError(std::string("GAITLAB_DATA=") + env + ": not a gaitlab data folder (no " +
                       kDataMarker + " in it)");
    return {without_trailing_slash(fs::absolute(env).lexically_normal().string()), "GAITLAB_DATA"};
  }
  if (!executable.empty()) {
    // lexically_normal: <prefix>/bin/../share/gaitlab reads <prefix>/share/gaitlab in messages.
    const fs::path share =
        (fs::path(executable).parent_path() / ".." / "share" / "gaitlab").lexically_normal();
    if (holds_data(share))
      return {without_trailing_slash(share.string()), "next to the executable"};
  }
  return {without_trailing_slash(source_tree), "source tree"};
}

const DataRoot& data_root() {
  static const DataRoot root = [] {
    std::error_code ec;
    // Linux names the running binary here, symlinks resolved: a `gaitlab` linked into PATH still
    // finds the prefix it was installed to.
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return find_data_root(std::getenv("GAITLAB_DATA"), ec ? std::string() : exe.string(),
                          GAITLAB_SOURCE_DIR);
  }();
  return root;
}

const std::string& source_dir() {
  return data_root().dir;
}

std::string source_path(const std::string& relative) {
  return source_dir() + "/" + relative;
}

}  // namespace gaitlab
