// MPI ranks behind the Evaluator (core/mpi.hpp): the wire format, a worker's thrown rollout, and
// `mpirun -np 2|3 gaitlab optimise` against threads only: byte-identical files, kill -9 of a
// worker and of rank 0 then --resume on another rank count, an input error's exit 2. The
// mpirun tests skip only in a build without MPI; ctest sets OpenMPI's allow-as-root variables
// on this binary's tests (tests/CMakeLists.txt).
#include "core/mpi.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "core/csv.hpp"
#include "core/evaluator.hpp"
#include "core/physics.hpp"
#include "driver/run_files.hpp"
#include "driver/run_folder.hpp"
#include "mpiexec_path.hpp"
#include "tests/gaitlab_binary.hpp"
#include "tests/studies/table_md.hpp"
#include "tests/temp_path.hpp"

using namespace gaitlab;
namespace fs = std::filesystem;

namespace {

bool bits_equal(const Vector& a, const Vector& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

std::string bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Throws for x0 > 0.5; counts its evaluations in this process.
std::atomic<int> local_calls{0};
class Throwing : public Problem {
 public:
  std::string name() const override { return "throwing"; }
  std::size_t dimension() const override { return 2; }
  Vector lower() const override { return {0, 0}; }
  Vector upper() const override { return {1, 1}; }
  std::vector<ObjectiveInfo> objectives() const override {
    return {{"f", Sense::minimise, "-"}, {"g", Sense::maximise, "-"}};
  }
  std::vector<std::string> metric_names() const override { return {"m"}; }
  Evaluation evaluate(const Vector& x) const override {
    ++local_calls;
    if (x[0] > 0.5) throw std::runtime_error("x0 too large: " + std::to_string(x[0]));
    Evaluation e;
    e.objectives = {std::sin(x[0] * 7.0) / 3.0, x[1] * x[0]};
    e.metrics = {x[0] - x[1]};
    e.violation = x[1] > 0.8 ? x[1] - 0.8 : 0.0;
    return e;
  }
};

bool have_mpi() {
  return mpi::compiled() && std::string(GAITLAB_MPIEXEC).size() > 0;
}
#define SKIP_WITHOUT_MPI() \
  if (!have_mpi()) GTEST_SKIP() << "this build has no MPI (CMake did not find it)"

std::string mpirun(int ranks) {
  return std::string(GAITLAB_MPIEXEC) + " --oversubscribe -np " + std::to_string(ranks) + " ";
}

// Runs a shell command (a timeout kills a hang), stderr into `err` and stdout into `out` when
// given; its exit code.
int shell(const std::string& cmd, std::string* err = nullptr, std::string* out = nullptr) {
  const fs::path e = gaitlab::testing::temp_path("stderr.txt");
  const fs::path o = gaitlab::testing::temp_path("stdout.txt");
  const int status = std::system(
      ("timeout 120 " + cmd + " >" + (out ? o.string() : "/dev/null") + " 2>" + e.string())
          .c_str());
  if (err) *err = bytes(e);
  if (out) *out = bytes(o);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path fresh(const std::string& name) {
  const fs::path d = gaitlab::testing::temp_path(name);
  fs::remove_all(d);
  return d;
}

// history.csv without its wall-time column.
std::vector<std::vector<std::string>> history_untimed(const fs::path& dir) {
  CsvTable t = read_csv((dir / "history.csv").string());
  const std::size_t el = t.column("elapsed_s");
  for (auto& r : t.rows) r.erase(r.begin() + static_cast<long>(el));
  return t.rows;
}

// state.toml with its wall time (and that column's history checksum) taken out, as text.
std::string state_untimed(const fs::path& dir) {
  CheckpointState s = parse_state_toml(bytes(dir / "checkpoint/state.toml"), dir.string());
  s.elapsed_s = 0.0;
  s.history.erase("elapsed_s");
  return state_toml(s);
}

void expect_same_run(const fs::path& a, const fs::path& b, bool best) {
  SCOPED_TRACE(a.string() + " vs " + b.string());
  ASSERT_TRUE(fs::exists(a / "front.csv"));
  ASSERT_TRUE(fs::exists(b / "front.csv"));
  EXPECT_EQ(bytes(a / "front.csv"), bytes(b / "front.csv"));
  EXPECT_EQ(bytes(a / "checkpoint/population.csv"), bytes(b / "checkpoint/population.csv"));
  EXPECT_EQ(history_untimed(a), history_untimed(b));
  EXPECT_EQ(state_untimed(a), state_untimed(b));
  EXPECT_EQ(fs::exists(a / "best.toml"), best);
  if (best) {
    EXPECT_EQ(bytes(a / "best.toml"), bytes(b / "best.toml"));
  }
}

const std::string kZdt1 =
    "optimise --optimiser nsga2 --problem zdt1 --population 40 "
    "--generations 4 --seed 3 --threads 1 --out ";
const std::string kGait =
    "optimise --optimiser nsga2 --gait basic --population 4 "
    "--generations 1 --seed 5 --out ";
// Every generation checkpointed (the default is one per second), so the kill lands between.
const std::string kGaitLong =
    "optimise --optimiser nsga2 --gait basic --population 4 "
    "--generations 3 --seed 5 --threads 1 --checkpoint-seconds 0 --out ";

std::size_t checkpointed_generation(const fs::path& dir) {
  const std::string s = bytes(dir / "checkpoint/state.toml");
  const auto at = s.find("\ngeneration = ");  // not evaluations_per_generation in config
  return at == std::string::npos ? 0 : std::stoul(s.substr(at + 14));
}

// runs.csv without its last column (seconds).
std::string without_seconds(const std::string& text) {
  std::istringstream in(text);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

// The pid of MPI rank `rank` among the children of mpirun `parent`; 0 when not found.
pid_t rank_pid(pid_t parent, int rank) {
  const std::string want = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid != parent) continue;
    const std::string env = bytes(entry.path() / "environ");
    std::size_t at = 0;
    for (std::size_t end; (end = env.find('\0', at)) != std::string::npos; at = end + 1)
      if (env.compare(at, end - at, want) == 0) return std::stoi(name);
  }
  return 0;
}

// Starts `mpirun -np ranks gaitlab <args>`, kill -9s rank `victim` once generation 1 is
// checkpointed, and waits for mpirun to end the job (it must not hang).
void kill_rank_mid_run(int ranks, int victim, const std::string& args, const fs::path& out) {
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    setpgid(0, 0);
    const std::string cmd = "exec " + mpirun(ranks) + GAITLAB_BINARY + " " + args +
                            " >/dev/null "
                            "2>/dev/null";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (checkpointed_generation(out) < 1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const pid_t target = rank_pid(pid, victim);
  ASSERT_GT(target, 0) << "rank " << victim << " not found";
  ASSERT_EQ(kill(target, SIGKILL), 0);
  int status = 0;
  const auto limit = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > limit) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      FAIL() << "mpirun did not end the job after rank " << victim << " died";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the job ended normally";
  ASSERT_FALSE(fs::exists(out / "front.csv")) << "the run finished before it could be killed";
}

}  // namespace

TEST(MpiWire, EvaluationRoundTripsBitExact) {
  Evaluation e;
  e.objectives = {-0.0, std::numeric_limits<double>::quiet_NaN(), 1e-310, -1.5};
  e.feasible = false;
  e.reason = std::string("walk failed: \0 body", 19);
  e.violation = 0.25;
  e.metrics = {std::numeric_limits<double>::infinity(), 3.0};
  std::string buf;
  mpi::pack(e, buf);
  mpi::pack(Evaluation{}, buf);
  std::size_t pos = 0;
  const Evaluation a = mpi::unpack(buf, pos);
  const Evaluation b = mpi::unpack(buf, pos);
  EXPECT_EQ(pos, buf.size());
  EXPECT_TRUE(bits_equal(a.objectives, e.objectives));
  EXPECT_TRUE(bits_equal(a.metrics, e.metrics));
  EXPECT_FALSE(a.feasible);
  EXPECT_EQ(a.reason, e.reason);
  EXPECT_EQ(a.violation, 0.25);
  EXPECT_TRUE(b.feasible);
  EXPECT_TRUE(b.objectives.empty());
}

TEST(MpiWire, TruncatedMessageThrows) {
  Evaluation e;
  e.objectives = {1.0, 2.0};
  e.reason = "why";
  std::string buf;
  mpi::pack(e, buf);
  for (std::size_t n = 0; n < buf.size(); ++n) {
    std::size_t pos = 0;
    EXPECT_THROW(mpi::unpack(buf.substr(0, n), pos), std::runtime_error) << n;
  }
}

// Under mpirun this test is both sides: workers serve, rank 0 evaluates through them.
TEST(MpiRanks, WorkerRolloutThatThrowsIsInfeasibleWithItsReason) {
  SKIP_WITHOUT_MPI();
  if (!std::getenv("OMPI_COMM_WORLD_SIZE")) {
    // The parent: this test again, as 3 ranks.
    std::string err;
    const int code = shell(
        mpirun(3) + "/proc/" + std::to_string(getpid()) + "/exe --gtest_filter=MpiRanks.*", &err);
    EXPECT_EQ(code, 0) << err;
    return;
  }
  int argc = 0;
  char** argv = nullptr;
  mpi::Session session(argc, argv);
  ASSERT_EQ(mpi::size(), 3);
  Throwing problem;
  if (session.worker()) {
    EXPECT_EQ(session.serve([](const std::string& d) -> std::unique_ptr<Problem> {
      if (d != "throwing v1") throw std::runtime_error("unknown descriptor '" + d + "'");
      return std::make_unique<Throwing>();
    }),
              0);
    EXPECT_GT(local_calls.load(), 0);  // a worker evaluated (both do, unless one was slow)
    return;
  }
  ASSERT_TRUE(mpi::active());
  std::vector<Vector> batch;
  for (int i = 0; i < 23; ++i) batch.push_back({(i % 10) / 9.0, (i % 7) / 6.0});
  Evaluator remote(2);
  remote.set_remote(&problem, "throwing v1");
  const std::vector<Evaluation> got = remote.evaluate(problem, batch);
  EXPECT_EQ(local_calls.load(), 0);  // none ran on rank 0
  const Evaluator here(1);
  const std::vector<Evaluation> want = here.evaluate(problem, batch);
  ASSERT_EQ(got.size(), want.size());
  int thrown = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(got[i].feasible, want[i].feasible);
    EXPECT_EQ(got[i].reason, want[i].reason);
    EXPECT_TRUE(bits_equal(got[i].objectives, want[i].objectives));
    EXPECT_TRUE(bits_equal(got[i].metrics, want[i].metrics));
    EXPECT_EQ(got[i].violation, want[i].violation);
    if (!got[i].feasible) {
      ++thrown;
      EXPECT_NE(got[i].reason.find("x0 too large"), std::string::npos) << got[i].reason;
    }
  }
  EXPECT_GT(thrown, 0);
  EXPECT_EQ(remote.count(), batch.size());
  // A descriptor the workers cannot build is an internal error, and the ranks stay usable.
  Evaluator bad(1);
  bad.set_remote(&problem, "no such problem");
  try {
    bad.evaluate(problem, batch);
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("could not build the problem"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(remote.evaluate(problem, {batch[0]})[0].objectives, want[0].objectives);
}

TEST(MpiCli, Zdt1ByteIdenticalOnTwoAndThreeRanks) {
  SKIP_WITHOUT_MPI();
  const fs::path t = fresh("threads"), r2 = fresh("ranks2"), r3 = fresh("ranks3");
  std::string err;
  ASSERT_EQ(shell(std::string(GAITLAB_BINARY) + " " + kZdt1 + t.string(), &err), 0) << err;
  ASSERT_EQ(shell(mpirun(2) + GAITLAB_BINARY + " " + kZdt1 + r2.string(), &err), 0) << err;
  ASSERT_EQ(shell(mpirun(3) + GAITLAB_BINARY + " " + kZdt1 + r3.string(), &err), 0) << err;
  expect_same_run(t, r2, false);
  expect_same_run(t, r3, false);
}

TEST(MpiCli, GaitByteIdenticalOnTwoAndThreeRanksAndAnyThreads) {
  SKIP_WITHOUT_MPI();
  const fs::path t = fresh("threads"), r2 = fresh("ranks2"), r3 = fresh("ranks3");
  std::string err;
  ASSERT_EQ(shell(std::string(GAITLAB_BINARY) + " " + kGait + t.string(), &err), 0) << err;
  ASSERT_EQ(shell(mpirun(2) + GAITLAB_BINARY + " " + kGait + r2.string() + " --threads 2", &err), 0)
      << err;
  ASSERT_EQ(shell(mpirun(3) + GAITLAB_BINARY + " " + kGait + r3.string(), &err), 0) << err;
  expect_same_run(t, r2, true);
  expect_same_run(t, r3, true);
}

// The workers build the gait problem on rank 0's physics: MuJoCo, robust over both engines,
// another stiffness; the run equals the threads-only one byte for byte.
TEST(MpiCli, GaitOnOtherPhysicsByteIdenticalOnTwoRanks) {
  SKIP_WITHOUT_MPI();
  if (!engine_available(PhysicsOptions::Engine::mujoco)) GTEST_SKIP() << "no MuJoCo";
  for (const std::string physics :
       {" --engine mujoco", " --engines bullet,mujoco", " --kp 20 --substeps 3"}) {
    const fs::path t = fresh("threads"), r2 = fresh("ranks2");
    std::string err;
    ASSERT_EQ(shell(std::string(GAITLAB_BINARY) + " " + kGait + t.string() + physics, &err), 0)
        << err;
    ASSERT_EQ(shell(mpirun(2) + GAITLAB_BINARY + " " + kGait + r2.string() + physics, &err), 0)
        << physics << ": " << err;
    expect_same_run(t, r2, true);
  }
}

TEST(MpiCli, KillNineOfAWorkerThenResumeOnThreeRanks) {
  SKIP_WITHOUT_MPI();
  const fs::path whole = fresh("whole"), killed = fresh("killed");
  std::string err;
  ASSERT_EQ(shell(std::string(GAITLAB_BINARY) + " " + kGaitLong + whole.string(), &err), 0) << err;
  kill_rank_mid_run(2, 1, kGaitLong + killed.string(), killed);
  ASSERT_EQ(
      shell(mpirun(3) + GAITLAB_BINARY + " " + kGaitLong + killed.string() + " --resume", &err), 0)
      << err;
  expect_same_run(whole, killed, true);
}

TEST(MpiCli, KillNineOfRankZeroThenResumeOnTwoRanks) {
  SKIP_WITHOUT_MPI();
  const fs::path whole = fresh("whole"), killed = fresh("killed");
  std::string err;
  ASSERT_EQ(shell(std::string(GAITLAB_BINARY) + " " + kGaitLong + whole.string(), &err), 0) << err;
  kill_rank_mid_run(3, 0, kGaitLong + killed.string(), killed);
  ASSERT_EQ(
      shell(mpirun(2) + GAITLAB_BINARY + " " + kGaitLong + killed.string() + " --resume", &err), 0)
      << err;
  expect_same_run(whole, killed, true);
}

TEST(MpiCli, InputErrorExitsTwoUnderMpirunWithoutHanging) {
  SKIP_WITHOUT_MPI();
  const fs::path out = fresh("bad");
  std::string err;
  EXPECT_EQ(shell(mpirun(3) + GAITLAB_BINARY +
                      " optimise --problem zdt1 --optimiser nsga2 "
                      "--population 0 --out " +
                      out.string(),
                  &err),
            2);
  EXPECT_NE(err.find("gaitlab: error: --population"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out / "history.csv"));
  // An error found in the run folder, after the problem was built: --resume of a folder with no
  // run.
  fs::create_directories(out);
  EXPECT_EQ(shell(mpirun(2) + GAITLAB_BINARY + " " + kZdt1 + out.string() + " --resume", &err), 2);
  EXPECT_NE(err.find("gaitlab: error:"), std::string::npos) << err;
}

TEST(MpiCli, ExperimentRunsWholeRunsOnTheWorkersWithTheThreadsOnlyFiles) {
  SKIP_WITHOUT_MPI();
  const std::string grid =
      std::string(GAITLAB_BINARY) +
      " experiment --problems zdt1,dtlz2 --optimisers nsga2,random --seeds 3 --evaluations 200 "
      "--population 20 --threads 1 --out ";
  const fs::path t = fresh("threads"), r = fresh("ranks3");
  std::string err, out;
  ASSERT_EQ(shell(grid + t.string(), &err), 0) << err;
  ASSERT_EQ(shell(mpirun(3) + grid + r.string() + " --json", &err, &out), 0) << err;
  const std::string a = bytes(t / "runs.csv");
  EXPECT_NE(a, without_seconds(a));
  EXPECT_EQ(without_seconds(a), without_seconds(bytes(r / "runs.csv")));
  for (const char* f : {"history.csv", "summary.csv", "summary.md", "references.csv"})
    EXPECT_EQ(bytes(t / f), bytes(r / f)) << f;
  for (const char* p : {"zdt1", "dtlz2"})
    for (const char* o : {"nsga2", "random"})
      for (int k = 1; k <= 3; ++k) {
        const fs::path run = r / "runs" / p / o / ("seed" + std::to_string(k));
        EXPECT_EQ(bytes(run / "front.csv"),
                  bytes(t / "runs" / p / o / run.filename() / "front.csv"))
            << run;
        EXPECT_FALSE(fs::exists(run / "gaitlab.lock")) << "a finished run keeps its lock";
      }
  // The two workers ran the 12 runs, never rank 0 (the folder's).
  const auto by_rank = nlohmann::json::parse(out)["runs_by_rank"];
  ASSERT_EQ(by_rank.size(), 3u) << out;
  EXPECT_EQ(by_rank[0], 0);
  EXPECT_GT(by_rank[1], 0);
  EXPECT_GT(by_rank[2], 0);
  EXPECT_EQ(by_rank[1].get<int>() + by_rank[2].get<int>(), 12);
}

// The table's optimisation jobs go to the workers as whole runs (studies/batch.hpp), into a
// --work folder every rank sees; the table is the threads-only one but for its wall-time line.
TEST(MpiCli, TableJobsRunOnTheWorkersAndGiveTheThreadsOnlyTable) {
  SKIP_WITHOUT_MPI();
  const std::string table = std::string(GAITLAB_BINARY) +
                            " table --seeds 1 --generations 1 --no-honest --no-plot --quiet "
                            "--threads 1 ";
  const fs::path t = fresh("table-threads"), r = fresh("table-ranks3");
  std::string err;
  ASSERT_EQ(shell(table + "--out " + (t / "out").string(), &err), 0) << err;
  ASSERT_EQ(shell(mpirun(3) + table + "--work " + (r / "work").string() + " --out " +
                      (r / "out").string(),
                  &err),
            0)
      << err;
  for (const char* f : {"table.csv", "outcomes.csv", "nsga2_basic_front.csv",
                        "nsga2_tripod_front.csv", "params/trained_basic.toml"})
    EXPECT_EQ(bytes(t / "out" / f), bytes(r / "out" / f)) << f;
  const std::string ranked = bytes(r / "out/table.md");
  EXPECT_EQ(gaitlab::testing::table_md_body(bytes(t / "out/table.md")),
            gaitlab::testing::table_md_body(ranked));
  EXPECT_NE(ranked.find("on 2 MPI worker ranks (1 threads each)"), std::string::npos) << ranked;
  // Rank 0 read the workers' finished runs back: that is not a resume from --work.
  EXPECT_EQ(ranked.find("resumed from `--work`"), std::string::npos) << ranked;
}

TEST(MpiCli, ExperimentRunRefusedOnAWorkerIsAnExitTwo) {
  SKIP_WITHOUT_MPI();
  const fs::path r = fresh("damaged");
  const std::string grid = std::string(GAITLAB_BINARY) +
                           " experiment --problems zdt1 --optimisers random --seeds 3 "
                           "--generations 2 --threads 1 --out " +
                           r.string();
  std::string err;
  ASSERT_EQ(shell(grid, &err), 0) << err;
  // Two runs to do: seed 3 from scratch, seed 2 from a checkpoint that is damaged, which the
  // worker that gets it refuses (an InputError there, an exit 2 here).
  fs::remove_all(r / "runs/zdt1/random/seed3");
  const fs::path seed2 = r / "runs/zdt1/random/seed2";
  fs::remove(seed2 / "front.csv");
  std::ofstream(seed2 / "checkpoint/state.toml", std::ios::trunc) << "generation = 1\n";
  fs::remove(r / "summary.md");
  EXPECT_EQ(shell(mpirun(3) + grid, &err), 2);
  EXPECT_NE(err.find("gaitlab: error: "), std::string::npos) << err;
  EXPECT_NE(err.find("state.toml"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(r / "summary.md"));
}

// The one test of a build without MPI (it skips with MPI, where these variables would start a
// real MPI_Init): started as one of several ranks, every rank would run the whole command.
TEST(MpiNone, StartedAsSeveralRanksWithoutMpiExitsTwoAndWritesNothing) {
  if (mpi::compiled()) GTEST_SKIP() << "this build has MPI: the MpiCli tests cover mpirun";
  const fs::path out = fresh("nompi");
  std::string err;
  EXPECT_EQ(shell("env OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=0 " +
                      std::string(GAITLAB_BINARY) + " " + kZdt1 + out.string(),
                  &err),
            2);
  EXPECT_NE(err.find("gaitlab: error: this build has no MPI"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  err.clear();
  EXPECT_EQ(shell("env OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=1 " +
                      std::string(GAITLAB_BINARY) + " " + kZdt1 + out.string(),
                  &err),
            2);
  EXPECT_EQ(err, "");  // the other ranks are silent: the message appears once
  EXPECT_FALSE(fs::exists(out));
  // One process, as the message says: it runs.
  EXPECT_EQ(shell(std::string(GAITLAB_BINARY) + " " + kZdt1 + out.string(), &err), 0) << err;
}
