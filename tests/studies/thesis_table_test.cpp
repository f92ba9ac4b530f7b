// A reduced `gaitlab table` (1 seed, 2 generations): the files, their columns and outcome names.
#include "studies/thesis_table.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/paths.hpp"
#include "core/physics_mujoco.hpp"
#include "robots/steve/rollout.hpp"
#include "tests/studies/table_md.hpp"
#include "tests/temp_path.hpp"

using namespace gaitlab;
namespace fs = std::filesystem;

TEST(ThesisTable, ReducedTableWritesEveryFileWithTheReferenceColumns) {
  // A folder name with a quote and a command substitution: the plot still lands (no shell
  // between the table and plot_front.py) and nothing runs.
  const auto out = gaitlab::testing::temp_path("table 'q' $(touch table_pwned)").string();
  fs::remove("table_pwned");  // touched in the working folder if a shell ran it
  fs::remove_all(out);
  // An earlier table's folder, as results/thesis/ is committed (no lock file): its files are the
  // table's to replace; a file the table does not write stays.
  fs::create_directories(out);
  std::ofstream(out + "/table.csv") << "# gaitlab table: an earlier one\noutcome\nbasic\n";
  std::ofstream(out + "/notes.txt") << "keep";
  TableOptions o;
  o.out = out;
  o.seeds = 1;
  o.generations = 1;  // the smallest table: NSGA-II still gets a (cut) generation of its own
  o.refine_evaluations = 4;
  o.honest_population = 4;
  o.honest_generations = 1;
  o.quiet = true;
  const auto r = run_table(o);
  for (auto f : {"table.md", "table.csv", "front.png", "outcomes.csv", "nsga2_basic_front.csv",
                 "nsga2_tripod_front.csv", "params/basic.toml", "params/trained_basic.toml",
                 "params/tripod.toml", "params/trained_tripod.toml"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  const auto t = read_csv(out + "/table.csv");
  const auto ref = read_csv(source_path("data/reference/thesis_table.csv"));
  for (auto& c : ref.columns) EXPECT_TRUE(t.has_column(c)) << c;
  for (auto c : {"slip_ratio", "support_ratio", "evaluations", "fitness_q1", "speed_q3"})
    EXPECT_TRUE(t.has_column(c)) << c;
  for (auto c :
       {"leg_contact_steps", "max_sector_deg", "left_sector", "feasible_seeds", "torque_reversals",
        "chatters", "converged", "worst", "substeps_fine", "speed_mps_fine", "lateral_m_fine",
        "rotation_deg_fine", "gyro_deg_fine", "slip_ratio_fine", "max_sector_deg_fine"})
    EXPECT_TRUE(t.has_column(c)) << c;
  // The physics cross-check: the presets hold their servos still (no chatter) and converge in
  // the physics step: at 4x finer steps within the tolerances of robots/steve/convergence.hpp.
  for (std::size_t i : {0u, 2u}) {
    EXPECT_EQ(t.number(i, t.column("torque_reversals")), 0.0) << i;
    EXPECT_EQ(t.number(i, t.column("chatters")), 0.0) << i;
    EXPECT_EQ(t.number(i, t.column("converged")), 1.0) << i;
    EXPECT_EQ(t.rows[i][t.column("worst")], "") << i;
    EXPECT_EQ(t.number(i, t.column("substeps_fine")), 4.0 * PhysicsOptions{}.substeps) << i;
    EXPECT_NEAR(t.number(i, t.column("speed_mps_fine")), t.number(i, t.column("speed_mps")),
                0.05 * t.number(i, t.column("speed_mps_fine")))
        << i;
  }
  // The cross-engine check: each row with a walk re-run on the other engine (MuJoCo here), its
  // transfer ratio that engine's speed over the row's own.
  for (auto c :
       {"other_engine", "speed_mps_other", "rotation_deg_other", "gyro_deg_other",
        "slip_ratio_other", "transfer_ratio", "speed_mps_own", "engine_specific", "broken_other"})
    EXPECT_TRUE(t.has_column(c)) << c;
  if (mujoco_available())
    for (std::size_t i : {0u, 1u, 2u, 3u}) {
      EXPECT_EQ(t.rows[i][t.column("other_engine")], "mujoco " + mujoco_version()) << i;
      EXPECT_DOUBLE_EQ(
          t.number(i, t.column("transfer_ratio")),
          t.number(i, t.column("speed_mps_other")) / t.number(i, t.column("speed_mps_own")))
          << i;
      EXPECT_EQ(t.number(i, t.column("speed_mps_own")), t.number(i, t.column("speed_mps")));
      EXPECT_NE(t.number(i, t.column("speed_mps_other")), t.number(i, t.column("speed_mps")));
    }
  // The thesis's rows in its order, then the honest rows, the best of seeds, and (with both
  // engines) the robust rows: the honest runs scored on both engines.
  ASSERT_EQ(t.rows.size(), ref.rows.size() + (mujoco_available() ? 6 : 4));
  if (mujoco_available()) {
    EXPECT_EQ(t.rows[8][t.column("outcome")], "robust_basic");
    EXPECT_EQ(t.rows[9][t.column("outcome")], "robust_tripod");
    // The tripod preset meets the constraints on both engines: a robust walk exists, and its
    // figures are the worse engine's, so no better than its own engine's re-run.
    ASSERT_EQ(t.number(9, t.column("feasible_seeds")), 1.0);
    EXPECT_LE(t.number(9, t.column("speed_mps")), t.number(9, t.column("speed_mps_own")));
    EXPECT_LE(t.number(9, t.column("speed_mps")), t.number(9, t.column("speed_mps_other")));
    EXPECT_TRUE(fs::exists(out + "/params/robust_tripod.toml"));
    std::ifstream md(out + "/table.md");
    const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("Walks that transfer"), std::string::npos);
  }
  for (std::size_t i = 0; i < ref.rows.size(); ++i)
    EXPECT_EQ(t.rows[i][t.column("outcome")], ref.rows[i][ref.column("outcome")]);
  EXPECT_EQ(t.rows[4][t.column("outcome")], "honest_basic");
  EXPECT_EQ(t.rows[5][t.column("outcome")], "honest_tripod");
  EXPECT_EQ(t.rows[6][t.column("outcome")], "best_trained_basic");
  EXPECT_EQ(t.rows[7][t.column("outcome")], "best_trained_tripod");
  // One seed: the best seed is the median seed, and the median's interval is that one value.
  for (auto [i, best] : {std::pair<std::size_t, std::size_t>{1, 6}, {3, 7}}) {
    EXPECT_EQ(t.rows[best][t.column("seed")], t.rows[i][t.column("seed")]);
    EXPECT_EQ(t.number(i, t.column("speed_ci_lo")), t.number(i, t.column("speed_mps")));
    EXPECT_EQ(t.number(i, t.column("speed_ci_hi")), t.number(i, t.column("speed_mps")));
  }
  EXPECT_EQ(t.rows[0][t.column("speed_ci_lo")], "nan");  // a single rollout, not a median
  // The tripod preset meets every honesty constraint and NSGA-II starts from it: an honest walk
  // exists on any budget, and it keeps to the constraints it was trained under.
  ASSERT_EQ(t.number(5, t.column("feasible_seeds")), 1.0);
  EXPECT_LE(t.number(5, t.column("slip_ratio")), 0.2);
  EXPECT_EQ(t.number(5, t.column("leg_contact_steps")), 0.0);
  EXPECT_LE(t.number(5, t.column("max_sector_deg")), 22.5);
  EXPECT_GE(t.number(5, t.column("support_ratio")), 0.95);
  EXPECT_LE(t.number(5, t.column("rotation_deg")), 4.8228);
  EXPECT_LE(t.number(5, t.column("gyro_deg")), 88.1472);
  ASSERT_EQ(r.honest.size(), 2u);
  const auto& tripod = r.honest[1];
  EXPECT_EQ(tripod.constraints, honest_constraints("tripod"));
  // The ladder's first step is the honest walk itself (rollouts are deterministic), so it
  // breaks nothing; each later step commands more speed.
  ASSERT_EQ(tripod.ladder.size(), 4u);
  EXPECT_EQ(tripod.ladder[0].achieved_mps, t.number(5, t.column("speed_mps")));
  EXPECT_TRUE(tripod.ladder[0].broken.empty());
  for (std::size_t i = 1; i < tripod.ladder.size(); ++i)
    EXPECT_GT(tripod.ladder[i].commanded_mps, tripod.ladder[i - 1].commanded_mps);
  // The parameter files replay to the rows' own figures.
  const auto robot = steve::Robot::load();
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::string name = t.rows[i][t.column("outcome")];
    if ((name.rfind("honest_", 0) == 0 || name.rfind("robust_", 0) == 0) &&
        t.number(i, t.column("feasible_seeds")) == 0)
      continue;  // no honest walk found on this tiny budget: no params file
    const auto p = steve::load_walk_params(out + "/params/" + name + ".toml");
    auto walk = steve::run_walk(*robot, p);
    if (name.rfind("robust_", 0) == 0) {  // the worse engine's figures
      steve::RolloutOptions mj;
      mj.physics.engine = PhysicsOptions::Engine::mujoco;
      const auto other = steve::run_walk(*robot, p, mj);
      walk.forward_m = std::min(walk.forward_m, other.forward_m);
      walk.gyro_deg = std::max(walk.gyro_deg, other.gyro_deg);
    }
    EXPECT_EQ(walk.forward_m, t.number(i, t.column("forward_m"))) << name;
    EXPECT_EQ(walk.gyro_deg, t.number(i, t.column("gyro_deg"))) << name;
  }
  EXPECT_FALSE(fs::exists("table_pwned"));
  EXPECT_FALSE(fs::exists(out + "/gaitlab.lock")) << "a finished table keeps its lock file";
  std::ifstream notes(out + "/notes.txt");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(notes), {}), "keep");
  // Evaluations add up: per gait 1 default + 1 GA run + 1 NSGA-II run, then the refinement.
  EXPECT_EQ(r.rows.size(), mujoco_available() ? 10u : 8u);
  EXPECT_GT(r.evaluations, 4u * 10);
  EXPECT_EQ(r.pareto.size(), 2u);
  // Eq. (19) is monotone in each objective: a front that dominates the GA row is also as fit.
  for (const auto& p : r.pareto) {
    EXPECT_LE(p.dominating_seeds, p.fitter_seeds) << p.gait;
    EXPECT_LE(p.fitter_seeds, o.seeds) << p.gait;
  }
}

TEST(ThesisTable, RefusesAFolderThatHoldsNoEarlierTable) {
  const auto out = gaitlab::testing::temp_path("not_a_table").string();
  fs::remove_all(out);
  fs::create_directories(out);
  std::ofstream(out + "/table.csv") << "mine\n";
  TableOptions o;
  o.out = out;
  o.quiet = true;
  try {
    run_table(o);
    FAIL() << "wrote into a folder of other files";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--out '" + out +
                                         "' holds table.csv: it holds no "
                                         "earlier gaitlab table"),
              std::string::npos)
        << e.what();
  }
  std::ifstream in(out + "/table.csv");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "mine\n");
  EXPECT_FALSE(fs::exists(out + "/params"));
}

TEST(ThesisTable, RejectsBadOptions) {
  TableOptions o;
  o.seeds = 0;
  EXPECT_THROW(run_table(o), InputError);
  o = TableOptions{};
  o.generations = 0;
  EXPECT_THROW(run_table(o), InputError);
  o = TableOptions{};
  o.first_seed = 0;
  EXPECT_THROW(run_table(o), InputError);
  o = TableOptions{};
  o.honest_population = 3;
  EXPECT_THROW(run_table(o), InputError);
  o = TableOptions{};
  o.honest_generations = 0;
  EXPECT_THROW(run_table(o), InputError);
  o.honest = false;                // no honest rows: their budget is not checked
  EXPECT_FALSE(o.valid(nullptr));  // no --out
  o.out = "anywhere";
  EXPECT_TRUE(o.valid(nullptr));
  // A shard writes no table (so needs no --out) but runs its jobs into --work.
  o = TableOptions{};
  o.shard_index = 1;
  o.shard_count = 2;
  std::string why;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_THAT(why, ::testing::HasSubstr("--work"));
  o.work = "work";
  EXPECT_TRUE(o.valid(nullptr));
  o.shard_index = 3;
  EXPECT_FALSE(o.valid(nullptr));
}

namespace gaitlab {
namespace {

// plot_front.py no longer re-runs itself under another interpreter, so the table picks one
// that can plot before its first job (not 40 minutes in), and says which it tried.
TEST(ThesisTable, RefusesBeforeAnyJobWhenNoInterpreterCanPlot) {
  const auto out = gaitlab::testing::temp_path("table_no_python").string();
  std::filesystem::remove_all(out);
  ::setenv("GAITLAB_PYTHON", "/nonexistent/python3", 1);
  TableOptions o;
  o.out = out;
  o.quiet = true;
  try {
    run_table(o);
    ADD_FAILURE() << "a table without a plotting interpreter ran";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("GAITLAB_PYTHON '/nonexistent/python3'"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("--no-plot"), std::string::npos) << e.what();
  }
  ::unsetenv("GAITLAB_PYTHON");
  EXPECT_FALSE(std::filesystem::exists(out));  // nothing written
}

}  // namespace
}  // namespace gaitlab

TEST(ThesisTable, JobsSideBySideGiveTheTableOfOneJobAfterAnother) {
  // On 2 threads the table runs its optimisation jobs (and the refinement beside the physics
  // cross-checks) side by side, one thread each; on 1 thread one after another. Every file but
  // table.md's wall-time line is the same byte for byte.
  auto table = [](unsigned threads) {
    const auto out = gaitlab::testing::temp_path("table-threads" + std::to_string(threads));
    fs::remove_all(out);
    TableOptions o;
    o.out = out.string();
    o.seeds = 2;
    o.generations = 1;
    o.refine_evaluations = 4;
    o.honest_population = 4;
    o.honest_generations = 1;
    o.plot = false;
    o.quiet = true;
    o.threads = threads;
    const auto r = run_table(o);
    EXPECT_EQ(r.threads, threads);
    return out;
  };
  const auto one = table(1), two = table(2);
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  std::size_t compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(one)) {
    if (!e.is_regular_file()) continue;
    const auto rel = fs::relative(e.path(), one);
    ASSERT_TRUE(fs::exists(two / rel)) << rel;
    std::string a = bytes(e.path()), b = bytes(two / rel);
    if (rel == "table.md") {  // line 3 names the wall time and the thread count
      auto drop_line3 = [](std::string& s) {
        const auto l2 = s.find('\n', s.find('\n') + 1);
        s.erase(l2, s.find('\n', l2 + 1) - l2);
      };
      drop_line3(a);
      drop_line3(b);
    }
    EXPECT_EQ(a, b) << rel;
    ++compared;
  }
  EXPECT_GE(compared, 9u);  // table.md, table.csv, outcomes.csv, two fronts, four or more params
}

TEST(ThesisTable, ShardsThenARunOverTheirWorkGiveTheTableOfOneRun) {
  // --shard K/N runs its slice of the optimisation jobs into --work and writes no table; a run
  // without a shard over that --work resumes every finished job at no cost and writes the table
  // a single run writes (but for its "Produced by" line: wall time, and the resumed jobs).
  TableOptions o;
  o.seeds = 1;
  o.generations = 1;
  o.refine_evaluations = 4;
  o.honest = false;
  o.plot = false;
  o.quiet = true;
  o.threads = 2;
  const auto whole = gaitlab::testing::temp_path("table-whole"),
             work = gaitlab::testing::temp_path("table-shard-work"),
             merged = gaitlab::testing::temp_path("table-merged");
  for (const auto& p : {whole, work, merged}) fs::remove_all(p);
  TableOptions w = o;
  w.out = whole.string();
  run_table(w);
  for (std::size_t k = 1; k <= 2; ++k) {
    TableOptions s = o;
    s.work = work.string();
    s.shard_index = k;
    s.shard_count = 2;
    const auto r = run_table(s);
    EXPECT_TRUE(r.rows.empty());
  }
  EXPECT_TRUE(fs::exists(work / "ga-basic/seed1/checkpoint"));
  EXPECT_TRUE(fs::exists(work / "nsga2-tripod/seed1/checkpoint"));
  TableOptions m = o;
  m.work = work.string();
  m.out = merged.string();
  const auto r = run_table(m);
  EXPECT_EQ(r.resumed_jobs, 4u);  // the four optimisation jobs, all from the shards' folders
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (const char* f :
       {"table.csv", "outcomes.csv", "nsga2_basic_front.csv", "nsga2_tripod_front.csv",
        "params/trained_basic.toml", "params/trained_tripod.toml", "params/basic.toml"})
    EXPECT_EQ(bytes(whole / f), bytes(merged / f)) << f;
  EXPECT_EQ(gaitlab::testing::table_md_body(bytes(whole / "table.md")),
            gaitlab::testing::table_md_body(bytes(merged / "table.md")));
  EXPECT_NE(bytes(merged / "table.md").find("4 of its optimisation jobs resumed"),
            std::string::npos);
}
