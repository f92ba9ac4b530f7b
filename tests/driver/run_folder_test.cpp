#include "driver/run_folder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "driver/run_files.hpp"
#include "tests/cli_fixture.hpp"
#include "tests/temp_path.hpp"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = gaitlab::testing::temp_path(name);
  fs::remove_all(d);
  return d;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

// Regular files of a folder tree whose name is a write_file_atomic temporary.
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> out;
  for (auto& e : fs::recursive_directory_iterator(dir))
    if (is_temporary_name(e.path().filename().string())) out.push_back(e.path().string());
  return out;
}

TEST(RunFolder, ASecondOpenIsRefusedNamingTheHoldersPid) {
  const fs::path d = fresh_dir("locked");
  {
    RunFolder first(d.string(), "optimise");
    const std::string msg = message_of([&] { RunFolder second(d.string(), "optimise"); });
    EXPECT_THAT(msg, HasSubstr("--out '" + d.string() + "' is in use by another gaitlab run (pid " +
                               std::to_string(::getpid()) + ")"));
    // Another command on the same folder is refused alike.
    EXPECT_THAT(message_of([&] { RunFolder other(d.string(), "experiment"); }),
                HasSubstr("in use by another gaitlab run"));
  }
  EXPECT_NO_THROW(RunFolder again(d.string(), "optimise"));  // released with the first
}

// A lock file that is a symbolic link is refused, not followed: its target keeps its bytes. A
// FIFO or a folder there is refused too, without blocking.
TEST(RunFolder, ALockFileThatIsNotARegularFileIsRefusedNotFollowed) {
  const fs::path d = fresh_dir("lock_symlink"), target_dir = fresh_dir("lock_target");
  fs::create_directories(d);
  fs::create_directories(target_dir);
  const fs::path target = target_dir / "precious";
  std::ofstream(target) << "do not truncate me\n";
  fs::create_symlink(target, d / "gaitlab.lock");
  try {
    RunFolder f(d.string(), "optimise");
    ADD_FAILURE() << "a symlinked lock was followed";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("symbolic link"));
  }
  std::ifstream in(target);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "do not truncate me\n");
  const fs::path fifo = fresh_dir("lock_fifo");
  fs::create_directories(fifo);
  ASSERT_EQ(::mkfifo((fifo / "gaitlab.lock").c_str(), 0600), 0);
  EXPECT_THROW(RunFolder(fifo.string(), "optimise"), InputError);
  const fs::path folder = fresh_dir("lock_folder");
  fs::create_directories(folder / "gaitlab.lock");
  EXPECT_THROW(RunFolder(folder.string(), "optimise"), InputError);
}

// A folder a command refuses (it never claims it) is left as it was: the lock file and any folders
// the RunFolder created go again; a claimed one keeps its lock.
TEST(RunFolder, AnUnclaimedFolderLeavesNoTrace) {
  const fs::path base = fresh_dir("no_trace");
  { RunFolder f((base / "a/b").string(), "experiment"); }
  EXPECT_FALSE(fs::exists(base)) << "created folders stay";
  fs::create_directories(base / "foreign");
  std::ofstream(base / "foreign/notes.txt") << "mine\n";
  { RunFolder f((base / "foreign").string(), "experiment"); }
  EXPECT_FALSE(fs::exists(base / "foreign/gaitlab.lock"));
  EXPECT_TRUE(fs::exists(base / "foreign/notes.txt"));
  {
    RunFolder f((base / "mine").string(), "experiment");
    f.claim();
  }
  EXPECT_TRUE(fs::exists(base / "mine/gaitlab.lock"));
}

// A command that ends well removes its lock file; the next command on the folder takes a new
// one, and a process that opened the old file before it went locks nothing that counts.
TEST(RunFolder, AFinishedFolderHoldsNoLockFile) {
  const fs::path d = fresh_dir("finished");
  int stale = -1;
  {
    RunFolder f(d.string(), "optimise");
    f.claim();
    f.write("front.csv", "x\n1\n");
    stale = open_lock_file(d / "gaitlab.lock", "test");  // opened while the command runs
    f.finish();
    EXPECT_FALSE(fs::exists(d / "gaitlab.lock"));
  }
  EXPECT_FALSE(fs::exists(d / "gaitlab.lock")) << "the destructor brought it back";
  EXPECT_EQ(::flock(stale, LOCK_EX | LOCK_NB), 0);  // a lock on the removed file only
  {
    RunFolder again(d.string(), "optimise");
    EXPECT_EQ(again.previous_command(), "");
    EXPECT_EQ(again.entries(), std::vector<std::string>{"front.csv"});
    struct stat a {
    }, b{};
    ASSERT_EQ(::fstat(stale, &a), 0);
    ASSERT_EQ(::stat((d / "gaitlab.lock").c_str(), &b), 0);
    EXPECT_NE(a.st_ino, b.st_ino) << "the new command locked the removed file";
    // A second opener of the path sees the new command's lock.
    EXPECT_EQ(take_lock_file(d / "gaitlab.lock", LOCK_EX, "test"), -1);
  }
  ::close(stale);
}

TEST(RunFolder, RemembersWhoseFolderItIsOnlyOnceClaimed) {
  const fs::path d = fresh_dir("owner");
  {
    RunFolder f(d.string(), "optimise");
    EXPECT_EQ(f.previous_command(), "");
  }
  {
    RunFolder f(d.string(), "experiment");
    EXPECT_EQ(f.previous_command(), "");  // opened but never claimed by anyone
    f.claim();
  }
  RunFolder f(d.string(), "optimise");
  EXPECT_EQ(f.previous_command(), "experiment");
  EXPECT_TRUE(f.entries().empty()) << "the lock file is not an entry";
}

TEST(RunFolder, CreationErrorsNameTheFlagAndThePath) {
  EXPECT_THAT(message_of([] { RunFolder f("/proc/gaitlab_nope", "optimise"); }),
              HasSubstr("--out '/proc/gaitlab_nope': cannot create the folder"));
  const fs::path file = fresh_dir("afile");
  fs::create_directories(file.parent_path());
  std::ofstream(file) << "x";
  EXPECT_THAT(message_of([&] { RunFolder f(file.string(), "optimise"); }),
              HasSubstr("--out '" + file.string() + "' is a file, not a folder"));
  EXPECT_THAT(message_of([&] { RunFolder f((file / "sub").string(), "table", "--work"); }),
              HasSubstr("--work '" + (file / "sub").string() + "': cannot create the folder"));
}

TEST(RunFolder, ClaimRemovesOnlyAKilledWritersTemporaries) {
  const fs::path d = fresh_dir("temps");
  fs::create_directories(d / "checkpoint");
  for (const char* f : {"history.csv.tmp.123.0", "checkpoint/state.toml.tmp.99.7", "notes.tmp",
                        "history.csv", "a.tmp.x.1"})
    std::ofstream(d / f) << "x";
  RunFolder f(d.string(), "optimise");
  f.claim();
  EXPECT_TRUE(temporaries(d).empty());
  for (const char* kept : {"notes.tmp", "history.csv", "a.tmp.x.1"})
    EXPECT_TRUE(fs::exists(d / kept)) << kept;
}

TEST(RunFolder, TemporaryNames) {
  EXPECT_TRUE(is_temporary_name("history.csv.tmp.123.4"));
  EXPECT_TRUE(is_temporary_name(".tmp.1.0"));
  EXPECT_FALSE(is_temporary_name("history.csv"));
  EXPECT_FALSE(is_temporary_name("history.csv.tmp"));
  EXPECT_FALSE(is_temporary_name("x.tmp.12"));
  EXPECT_FALSE(is_temporary_name("x.tmp.a.1"));
  EXPECT_FALSE(is_temporary_name("x.tmpx.1.1"));
}

TEST(RunFolder, SingleOutputFileIsReplacedOnlyWithForce) {
  const fs::path d = fresh_dir("single");
  fs::create_directories(d);
  const std::string f = (d / "t.csv").string();
  EXPECT_NO_THROW(check_output_file(f, "--out", false));
  std::ofstream(f) << "mine";
  EXPECT_THAT(message_of([&] { check_output_file(f, "--trace", false); }),
              HasSubstr("--trace '" + f + "' exists; nothing is overwritten unless --force"));
  EXPECT_NO_THROW(check_output_file(f, "--out", true));
  EXPECT_THAT(message_of([&] { check_output_file(d.string(), "--out", true); }),
              HasSubstr("is a folder"));
}

// write_file_atomic (core/csv), as every folder write uses it.
TEST(RunFolder, AtomicWriteIntoAFolderFailsCleanly) {
  const fs::path d = fresh_dir("atomic");
  fs::create_directories(d / "x");
  EXPECT_THAT(message_of([&] { write_file_atomic((d / "x").string(), "data"); }),
              HasSubstr("it is a folder"));
  EXPECT_THAT(message_of([&] { write_file_atomic("/", "data"); }), HasSubstr("it is a folder"));
  for (auto& e : fs::directory_iterator("/"))
    EXPECT_FALSE(is_temporary_name(e.path().filename().string())) << e.path();
  // A failing rename (a folder where the file should go, written through a trailing name).
  fs::create_directories(d / "y" / "z");
  std::ofstream(d / "y" / "z" / "inside") << "keep";
  EXPECT_THROW(write_file_atomic((d / "y" / "z" / ".").string(), "data"), InputError);
  EXPECT_THROW(write_file_atomic((d / "f" / "sub").string() + "/", "data"), InputError);
  std::ofstream(d / "plain") << "a file";
  EXPECT_THAT(message_of([&] { write_file_atomic((d / "plain" / "sub").string(), "data"); }),
              HasSubstr("cannot create folder"));
  EXPECT_TRUE(temporaries(d).empty());
}

TEST(RunFolder, ConcurrentAtomicWritersNeverShareATemporary) {
  const fs::path d = fresh_dir("concurrent");
  fs::create_directories(d);
  const std::string target = (d / "history.csv").string();
  const std::string a(20000, 'a'), b(20000, 'b');
  std::atomic<int> failures{0};
  auto writer = [&](const std::string& text) {
    for (int i = 0; i < 200; ++i) try {
        write_file_atomic(target, text);
      } catch (const std::exception&) {
        ++failures;
      }
  };
  std::thread t1(writer, a), t2(writer, b);
  t1.join();
  t2.join();
  EXPECT_EQ(failures.load(), 0);
  const std::string final_text = read_file_bytes(target);
  EXPECT_TRUE(final_text == a || final_text == b) << "a mixed file of " << final_text.size();
  EXPECT_TRUE(temporaries(d).empty());
}

// ---- the CLI: every --out failure is a one-line exit 2 that names the flag and the path ------

class RunFolderCli : public testing::CliTest {};

TEST_F(RunFolderCli, UnusableOutFoldersExitTwoNamingFlagAndPath) {
  write("afile", "x");
  const std::string quick = " --problem zdt1 --optimiser random --population 4 --generations 1";
  expect_input_error("optimise" + quick + " --out /proc/gaitlab_x",
                     "--out '/proc/gaitlab_x': cannot create the folder");
  expect_input_error("optimise" + quick + " --out " + path("afile/sub"),
                     "--out '" + path("afile/sub") + "': cannot create the folder");
  expect_input_error("optimise" + quick + " --out " + path("afile"),
                     "--out '" + path("afile") + "' is a file, not a folder");
  expect_input_error(
      "experiment --problems zdt1 --optimisers random --seeds 1 --generations 1 --out "
      "/proc/gaitlab_x",
      "--out '/proc/gaitlab_x': cannot create the folder");
  expect_input_error("table --seeds 1 --generations 1 --no-plot --out " + path("afile/sub"),
                     "--out '" + path("afile/sub") + "'");
  EXPECT_EQ(read("afile"), "x");
}

TEST_F(RunFolderCli, OptimiseRefusesAFolderItDidNotWrite) {
  const std::string quick = " --problem zdt1 --optimiser random --population 4 --generations 1";
  fs::create_directories(path("d"));
  write("d/best.toml", "# mine\n");
  expect_input_error("optimise" + quick + " --out " + path("d"),
                     "--out '" + path("d") + "' holds best.toml: it is not a gaitlab optimise run");
  EXPECT_EQ(read("d/best.toml"), "# mine\n");
  EXPECT_FALSE(fs::exists(path("d/history.csv")));
}

TEST_F(RunFolderCli, ASecondRunOnAFolderInUseExitsTwo) {
  RunFolder held(path("busy"), "optimise");
  expect_input_error(
      "optimise --problem zdt1 --optimiser random --population 4 --generations 1 --out " +
          path("busy"),
      "'" + path("busy") + "' is in use by another gaitlab run (pid " + std::to_string(::getpid()) +
          ")");
  EXPECT_TRUE(held.entries().empty()) << "the refused run wrote into the folder";
}

TEST_F(RunFolderCli, TwoConcurrentRunsNeverMixTheirFiles) {
  // Both start at once: one owns the folder, the other exits 2 (or, if the first has already
  // finished, is refused as a fresh run into a finished run). Never two exit 0s.
  const std::string cmd = std::string(GAITLAB_BINARY) +
                          " optimise --problem zdt1 --optimiser random --population 8 "
                          "--generations 30 --out " +
                          path("both");
  const std::string script = "(" + cmd + " >/dev/null 2>" + path("e1") + "; echo $? >" +
                             path("c1") + ") & (" + cmd + " >/dev/null 2>" + path("e2") +
                             "; echo $? >" + path("c2") + ") & wait";
  ASSERT_EQ(std::system(script.c_str()), 0);
  const std::string c1 = read("c1"), c2 = read("c2");
  EXPECT_TRUE((c1 == "0\n" && c2 == "2\n") || (c1 == "2\n" && c2 == "0\n"))
      << c1 << c2 << read("e1") << read("e2");
  const std::string err = c1 == "2\n" ? read("e1") : read("e2");
  EXPECT_TRUE(err.find("in use by another gaitlab run") != std::string::npos ||
              err.find("already holds a run") != std::string::npos)
      << err;
  EXPECT_TRUE(temporaries(path("both")).empty());
}

TEST_F(RunFolderCli, TruefrontNeverReplacesAFileUnasked) {
  fs::create_directories(path("folder"));
  const std::string tf = "truefront --problem zdt1 --points 10 --out ";
  expect_input_error(tf + path("folder"), "--out '" + path("folder") + "' is a folder");
  EXPECT_TRUE(temporaries(dir_).empty());
  EXPECT_FALSE(fs::exists(path("folder.tmp")));
  write("t.csv", "mine\n");
  expect_input_error(tf + path("t.csv"), "exists; nothing is overwritten unless --force");
  EXPECT_EQ(read("t.csv"), "mine\n");
  ASSERT_EQ(run(tf + path("t.csv") + " --force").code, 0);
  EXPECT_EQ(read_csv(path("t.csv")).rows.size(), 10u);
}

TEST_F(RunFolderCli, EvaluateNeverReplacesAFileUnasked) {
  write("in.csv", "0.5,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n");
  write("out.csv", "mine\n");
  const std::string ev = "evaluate --problem zdt1 --in " + path("in.csv") + " --out ";
  expect_input_error(ev + path("out.csv"), "exists; nothing is overwritten unless --force");
  EXPECT_EQ(read("out.csv"), "mine\n");
  ASSERT_EQ(run(ev + path("out.csv") + " --force").code, 0);
  EXPECT_EQ(read_csv(path("out.csv")).rows.size(), 1u);
}

TEST_F(RunFolderCli, WalkTraceNeverReplacesAFileUnasked) {
  write("trace.csv", "mine\n");
  expect_input_error("walk --seconds 0.1 --trace " + path("trace.csv"),
                     "--trace '" + path("trace.csv") + "' exists");
  EXPECT_EQ(read("trace.csv"), "mine\n");
  ASSERT_EQ(run("walk --seconds 0.1 --force --trace " + path("trace.csv")).code, 0);
  EXPECT_GT(read_csv(path("trace.csv")).rows.size(), 0u);
}

}  // namespace
}  // namespace gaitlab
