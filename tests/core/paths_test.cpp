#include "core/paths.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "tests/temp_path.hpp"

using namespace gaitlab;
namespace fs = std::filesystem;

namespace {

// A folder laid out as a data root (only the marker file matters).
fs::path make_data(const fs::path& dir) {
  fs::create_directories(dir / "robots/steve");
  std::ofstream(dir / kDataMarker) << "<robot name=\"steve\"/>\n";
  return dir;
}

// An installed prefix: P/bin/gaitlab beside P/share/gaitlab.
fs::path make_prefix(const fs::path& prefix) {
  fs::create_directories(prefix / "bin");
  std::ofstream(prefix / "bin/gaitlab") << "";
  make_data(prefix / "share/gaitlab");
  return prefix;
}

class DataRootTest : public ::testing::Test {
 protected:
  // temp_path's folder is this test's own.
  void TearDown() override { fs::remove_all(gaitlab::testing::temp_path("").parent_path()); }
};

}  // namespace

TEST_F(DataRootTest, EnvironmentWinsOverTheExecutablesPrefix) {
  const fs::path data = make_data(gaitlab::testing::temp_path("data"));
  const fs::path prefix = make_prefix(gaitlab::testing::temp_path("prefix"));
  const DataRoot root =
      find_data_root(data.c_str(), (prefix / "bin/gaitlab").string(), "/no/source/tree");
  EXPECT_EQ(root.dir, data.string());
  EXPECT_EQ(root.found_by, "GAITLAB_DATA");
}

TEST_F(DataRootTest, EnvironmentWithoutDataIsAnInputErrorNamingIt) {
  const fs::path empty = gaitlab::testing::temp_path("empty");
  fs::create_directories(empty);
  const fs::path prefix = make_prefix(gaitlab::testing::temp_path("prefix"));
  try {
    find_data_root(empty.c_str(), (prefix / "bin/gaitlab").string(), "/no/source/tree");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("GAITLAB_DATA=" + empty.string()));
    EXPECT_THAT(e.what(), ::testing::HasSubstr(kDataMarker));
  }
  EXPECT_THROW(find_data_root("/no/such/folder", "", "/no/source/tree"), InputError);
}

TEST_F(DataRootTest, EnvironmentIsMadeAbsoluteWithoutTrailingSlash) {
  const fs::path base = gaitlab::testing::temp_path("cwd");
  make_data(base / "data");
  const fs::path cwd = fs::current_path();
  fs::current_path(base);
  const DataRoot root = find_data_root("./data/", "", "/no/source/tree");
  fs::current_path(cwd);
  EXPECT_EQ(root.dir, (base / "data").string());
}

TEST_F(DataRootTest, EmptyEnvironmentCountsAsUnset) {
  const fs::path prefix = make_prefix(gaitlab::testing::temp_path("prefix"));
  EXPECT_EQ(find_data_root("", (prefix / "bin/gaitlab").string(), "/src").found_by,
            "next to the executable");
  EXPECT_EQ(find_data_root(nullptr, "", "/src").found_by, "source tree");
}

TEST_F(DataRootTest, InstalledBinaryReadsItsOwnPrefix) {
  const fs::path prefix = make_prefix(gaitlab::testing::temp_path("prefix"));
  const DataRoot root = find_data_root(nullptr, (prefix / "bin/gaitlab").string(), "/src");
  EXPECT_EQ(root.dir, (prefix / "share/gaitlab").string());  // normalised: no bin/..
  EXPECT_EQ(root.found_by, "next to the executable");
}

TEST_F(DataRootTest, BuildTreeBinaryReadsTheSourceTree) {
  // A build folder has no ../share/gaitlab; one without the marker does not count either.
  const fs::path build = gaitlab::testing::temp_path("tree/build");
  fs::create_directories(build);
  fs::create_directories(build.parent_path() / "share/gaitlab/robots/steve");
  const DataRoot root = find_data_root(nullptr, (build / "gaitlab").string(), "/work/tree/");
  EXPECT_EQ(root.dir, "/work/tree");
  EXPECT_EQ(root.found_by, "source tree");
}

TEST_F(DataRootTest, ThisTestBinaryUsesTheSourceTree) {
  if (const char* env = std::getenv("GAITLAB_DATA"); env && *env)
    GTEST_SKIP() << "GAITLAB_DATA is set";
  EXPECT_EQ(data_root().found_by, "source tree");
  EXPECT_TRUE(fs::is_regular_file(source_path(kDataMarker)));
  EXPECT_EQ(source_path("robots/steve/gaits"), source_dir() + "/robots/steve/gaits");
}
