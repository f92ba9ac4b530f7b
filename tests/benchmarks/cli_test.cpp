// The evaluate / indicators / truefront subcommands, run as the user runs them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "benchmarks/problems.hpp"
#include "core/csv.hpp"
#include "tests/cli_fixture.hpp"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

// prefix + number, via a stream: `"x" + std::to_string(i)` trips a false GCC 12 -Wrestrict.
std::string name(const char* prefix, std::size_t i) {
  std::ostringstream s;
  s << prefix << i;
  return s.str();
}

using testing::Outcome;
class Cli : public testing::CliTest {};

TEST_F(Cli, TruefrontWritesTheSampledFront) {
  const Outcome r = run("truefront --problem zdt1 --points 100 --out " + path("t.csv") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["points"], 100);
  const CsvTable t = read_csv(path("t.csv"));
  EXPECT_EQ(t.comment_value("objectives"), "f1:min,f2:min");
  EXPECT_EQ(t.columns, (std::vector<std::string>{"f1", "f2"}));
  ASSERT_EQ(t.rows.size(), 100u);
  EXPECT_DOUBLE_EQ(t.number(50, 1), 1.0 - std::sqrt(t.number(50, 0)));
  EXPECT_EQ(run("truefront --problem dtlz2:4 --points 50 --out " + path("d.csv")).code, 0);
  EXPECT_EQ(read_csv(path("d.csv")).columns.size(), 4u);
  expect_input_error("truefront --problem nope --points 10 --out " + path("x.csv"), "'nope'");
  expect_input_error("truefront --problem zdt1 --points 0 --out " + path("x.csv"), "--points");
}

TEST_F(Cli, WfgFlagsReachTheProblemAndAreRefusedElsewhere) {
  // --position / --distance set k and l: the file names them, and evaluate sees k + l variables.
  Outcome r =
      run("truefront --problem wfg3:3 --position 4 --distance 2 --points 100 "
          "--out " +
          path("w.csv") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const CsvTable t = read_csv(path("w.csv"));
  EXPECT_THAT(t.comments[0], ::testing::HasSubstr("wfg3 (3 objectives)"));
  EXPECT_THAT(t.comments[0], ::testing::HasSubstr("k 4, l 2"));
  EXPECT_EQ(t.columns, (std::vector<std::string>{"f1", "f2", "f3"}));
  {
    std::ofstream in(path("z.csv"));
    in << "1,2,3,4,5,6\n";  // k + l = 6 variables
  }
  r = run("evaluate --problem wfg3:3 --position 4 --distance 2 --in " + path("z.csv") + " --out " +
          path("f.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  const CsvTable f = read_csv(path("f.csv"));
  const Vector want = make_benchmark("wfg3", 3, 4, 2)->evaluate({1, 2, 3, 4, 5, 6}).objectives;
  ASSERT_EQ(f.rows.size(), 1u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(f.number(0, i), want[i]);
  // The default k, l = 4, 20 needs 24 variables: the 6-column file is refused.
  expect_input_error("evaluate --problem wfg3 --in " + path("z.csv") + " --out " + path("g.csv"),
                     "6 fields, expected 24");
  r = run("indicators --front " + path("w.csv") +
          " --problem wfg3:3 --position 4 --distance 2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["reference"], nlohmann::json::parse("[3, 5, 7]"));  // 2m + 1
  EXPECT_LT(j["igd"].get<double>(), 0.2);
  // Refused for other problems, for bad values, and without --problem; nothing is written.
  expect_input_error("truefront --problem dtlz2 --position 4 --points 10 --out " + path("x.csv"),
                     "--position applies only to the WFG problems (wfg1..wfg9), not 'dtlz2'");
  expect_input_error(
      "evaluate --problem zdt1 --distance 4 --in " + path("z.csv") + " --out " + path("x.csv"),
      "--distance applies only to the WFG problems");
  expect_input_error("indicators --front " + path("w.csv") + " --problem osy --distance 4",
                     "--distance applies only to the WFG problems");
  expect_input_error("indicators --front " + path("w.csv") + " --position 4",
                     "--position needs --problem");
  expect_input_error("truefront --problem wfg2 --distance 3 --points 10 --out " + path("x.csv"),
                     "distance parameter l must be even, got 3");
  expect_input_error("truefront --problem wfg1:3 --position 3 --points 10 --out " + path("x.csv"),
                     "position parameter k must be a positive multiple of M - 1 = 2, got 3");
  expect_input_error("truefront --problem wfg1 --position 0 --points 10 --out " + path("x.csv"),
                     "--position");
  EXPECT_FALSE(fs::exists(path("x.csv")));
  EXPECT_THAT(run("truefront --help").out,
              ::testing::HasSubstr("wfg1-9, c1-dtlz1, c2-dtlz2, bnh, osy"));
}

TEST_F(Cli, EvaluateWritesConstraintColumnsForConstrainedProblems) {
  {
    std::ofstream in(path("b.csv"));
    in << "x0,x1\n0,3\n0,0\n";
  }
  const Outcome r = run("evaluate --problem bnh --in " + path("b.csv") + " --out " + path("e.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  const CsvTable t = read_csv(path("e.csv"));
  EXPECT_EQ(t.columns, (std::vector<std::string>{"f1", "f2", "g1", "g2", "feasible", "violation"}));
  ASSERT_EQ(t.rows.size(), 2u);
  // (0, 3): f = (36, 29), g1 = 0.36 broken, violation 0.36 / 1.36; (0, 0): g1 = 0, feasible.
  EXPECT_EQ(t.number(0, 0), 36.0);
  EXPECT_EQ(t.number(0, 2), 0.36);
  EXPECT_EQ(t.rows[0][4], "0");
  EXPECT_DOUBLE_EQ(t.number(0, 5), 0.36 / 1.36);
  EXPECT_EQ(t.rows[1][4], "1");
  EXPECT_EQ(t.number(1, 5), 0.0);
  EXPECT_THAT(t.comments, ::testing::Contains(::testing::HasSubstr("met when g_j <= 0")));
}

TEST_F(Cli, IndicatorsOnTheZdt1Front) {
  ASSERT_EQ(run("truefront --problem zdt1 --points 100 --out " + path("t.csv")).code, 0);
  Outcome r = run("indicators --front " + path("t.csv") + " --problem zdt1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"hypervolume", "igd", "igd_plus", "gd", "convergence", "spread", "reference"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["hypervolume"].get<double>(), 0.8714, 5e-5);
  EXPECT_EQ(j["reference"], nlohmann::json::parse("[1.1, 1.1]"));
  for (const char* key : {"igd", "igd_plus", "gd", "convergence", "spread"}) {
    ASSERT_TRUE(j[key].is_number()) << key;
    EXPECT_GE(j[key].get<double>(), 0.0) << key;
  }
  EXPECT_LT(j["convergence"].get<double>(), 1e-3);  // the points lie on the front
  EXPECT_LT(j["igd"].get<double>(), 0.01);

  // Without a problem: true-front indicators are null; reference = nadir + 10% of the range.
  r = run("indicators --front " + path("t.csv") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["igd"].is_null());
  EXPECT_TRUE(j["spread"].is_null());
  EXPECT_NEAR(j["reference"][0].get<double>(), 1.1, 1e-15);
  EXPECT_NEAR(j["reference"][1].get<double>(), 1.1, 1e-15);
  EXPECT_THAT(j["reference_source"].get<std::string>(), ::testing::HasSubstr("nadir"));

  // Normalised: ZDT1's true front already spans [0, 1]^2, so nothing moves.
  r = run("indicators --front " + path("t.csv") + " --problem zdt1 --normalise --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["hypervolume"].get<double>(), 0.8714, 5e-5);
}

TEST_F(Cli, IndicatorsHonourTheObjectivesLineAndSenses) {
  // speed is maximised, cost minimised; "note" is not an objective. Minimised: (-3, 1), (-1, 2).
  write("f.csv", "# a front\n# objectives: speed:max,cost:min\nnote,cost,speed\na,1,3\nb,2,1\n");
  // Reference speed 0 (worse than any), cost 4: (0-(-3))(4-1) + (0-(-1))... staircase = 3*3 + 0.
  const Outcome r = run("indicators --front " + path("f.csv") + " --reference 0,4 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["hypervolume"].get<double>(), 9.0);
  EXPECT_EQ(j["reference"], nlohmann::json::parse("[0.0, 4.0]"));
  EXPECT_EQ(j["objectives"], nlohmann::json::parse(R"(["speed", "cost"])"));
}

TEST_F(Cli, IndicatorsRejectBadInput) {
  ASSERT_EQ(run("truefront --problem zdt1 --points 20 --out " + path("t.csv")).code, 0);
  const std::string front = " --front " + path("t.csv");
  expect_input_error("indicators" + front + " --problem zdt9", "'zdt9'");
  write("three.csv", "a,b,c\n1,2,3\n");
  expect_input_error("indicators --front " + path("three.csv") + " --problem zdt1",
                     "3 objective columns");
  write("nan.csv", "f1,f2\n0.1,0.2\n0.3,nan\n");
  expect_input_error("indicators --front " + path("nan.csv"), "row 2");
  // 0.5 is not worse than the front's f1 = 1 point.
  expect_input_error("indicators" + front + " --reference 0.5,1.1", "not strictly worse");
  expect_input_error("indicators" + front + " --reference 1.1,1.1,1.1", "expected 2");
  expect_input_error("indicators" + front + " --normalise", "--normalise needs --problem");
  expect_input_error("indicators --front " + path("missing.csv"), "--front: no file");
  // The objective count is part of the problem's name; --objectives is no flag here.
  expect_input_error("indicators" + front + " --objectives 3", "--objectives");
  expect_input_error("indicators" + front + " --problem zdt1:3", "zdt1 has exactly 2 objectives");
  for (const char* cmd : {"indicators", "evaluate", "truefront"}) {
    const Outcome help = run(std::string(cmd) + " --help");
    EXPECT_EQ(help.code, 0) << cmd;
    EXPECT_THAT(help.out, ::testing::HasSubstr("--json")) << cmd;
  }
}

// Hypervolume by inclusion-exclusion over every subset of the (minimised) points: slow, but
// shares no code with analysis/indicators.cpp. Points must strictly dominate `ref`.
double brute_hypervolume(const std::vector<Vector>& pts, const Vector& ref) {
  double total = 0;
  for (std::size_t mask = 1; mask < (std::size_t{1} << pts.size()); ++mask) {
    double box = 1;
    int count = 0;
    for (std::size_t j = 0; j < ref.size(); ++j) {
      double worst = -INFINITY;
      for (std::size_t i = 0; i < pts.size(); ++i)
        if (mask >> i & 1) worst = std::max(worst, pts[i][j]);
      box *= ref[j] - worst;
    }
    for (std::size_t i = 0; i < pts.size(); ++i) count += mask >> i & 1;
    total += count % 2 ? box : -box;
  }
  return total;
}

// Issue 11: a gait front names the commanded speed (gene) and the achieved speed (objective);
// the hypervolume is of the objectives the file declares. Before, the gene and the objective
// were both "speed" and indicators took the first (the gene).
TEST_F(Cli, IndicatorsOfAGaitFrontUseItsObjectiveColumns) {
  const Outcome o =
      run("optimise --gait basic --optimiser nsga2 --population 4 --generations 1 "
          "--seed 3 --out " +
          path("g"));
  ASSERT_EQ(o.code, 0) << o.err;
  const CsvTable t = read_csv(path("g/front.csv"));  // throws on a repeated column name
  ASSERT_EQ(t.comment_value("objectives"), "speed:max,lateral:min,rotation:min,gyro:min");
  ASSERT_TRUE(t.has_column("x.speed"));
  const std::vector<std::string> names{"speed", "lateral", "rotation", "gyro"};
  std::vector<Vector> pts;
  bool gene_differs = false;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    Vector p;
    for (auto& n : names) p.push_back(t.number(r, t.column(n)));
    p[0] = -p[0];  // speed is maximised
    gene_differs = gene_differs || t.number(r, t.column("x.speed")) != -p[0];
    if (std::find(pts.begin(), pts.end(), p) == pts.end()) pts.push_back(p);
  }
  ASSERT_FALSE(pts.empty());
  ASSERT_LE(pts.size(), 12u);
  EXPECT_TRUE(gene_differs) << "commanded and achieved speed coincide: the test proves nothing";
  Vector ref(4, -INFINITY);
  for (auto& p : pts)
    for (std::size_t j = 0; j < 4; ++j) ref[j] = std::max(ref[j], p[j] + 1.0);
  const std::string given = format_double(-ref[0]) + "," + format_double(ref[1]) + "," +
                            format_double(ref[2]) + "," + format_double(ref[3]);
  const auto j = run_json("indicators --front " + path("g/front.csv") + " --reference " + given);
  ASSERT_TRUE(j.contains("hypervolume"));
  EXPECT_NEAR(j["hypervolume"].get<double>(), brute_hypervolume(pts, ref),
              1e-9 * brute_hypervolume(pts, ref));
  EXPECT_EQ(j["points"], pts.size());
  EXPECT_EQ(j["rows"], t.rows.size());
  EXPECT_EQ(j["objectives"], nlohmann::json(names));
  // A front file as start point: the command says which row of how many it took.
  const Outcome s =
      run("optimise --gait basic --optimiser random --population 2 --generations 1 "
          "--start " +
          path("g/front.csv") + " --out " + path("s"));
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_THAT(s.out, ::testing::HasSubstr("start: row 1 of " + std::to_string(t.rows.size()) +
                                          " rows read from " + path("g/front.csv")));
  // A file in the old layout (gene and objective both "speed") is refused, naming file and column.
  write("old.csv", "# objectives: speed:max,cost:min\nindividual,speed,speed,cost\n0,0.3,0.1,1\n");
  expect_input_error("indicators --front " + path("old.csv"), "column 'speed' appears twice");
  expect_input_error("indicators --front " + path("old.csv"), path("old.csv"));
}

// Duplicated objective vectors count once, and the output says how many rows and points.
TEST_F(Cli, IndicatorsCountDistinctPoints) {
  write("d.csv", "# objectives: f1:min,f2:min\nf1,f2\n0,1\n1,0\n0,1\n0,1\n0.5,0.5\n");
  const auto j = run_json("indicators --front " + path("d.csv") + " --problem zdt1");
  EXPECT_EQ(j["rows"], 5);
  EXPECT_EQ(j["points"], 3);
  write("u.csv", "# objectives: f1:min,f2:min\nf1,f2\n0,1\n1,0\n0.5,0.5\n");
  const auto u = run_json("indicators --front " + path("u.csv") + " --problem zdt1");
  for (const char* key : {"hypervolume", "igd", "gd", "spread"})
    EXPECT_EQ(j[key], u[key]) << key;  // a repeated point changes no indicator
  // Errors name the file's row, not the index among distinct points.
  write("late.csv", "f1,f2\n0,1\n0,1\n0,1\n1,0\n");
  expect_input_error("indicators --front " + path("late.csv") + " --reference 0.9,1.1", "(row 4)");
  const Outcome r = run("indicators --front " + path("d.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::HasSubstr("read 5 rows of " + path("d.csv") +
                                          "; 3 distinct points used (2 repeated"));
}

// Every printed number is finite: an overflowing hypervolume is an input error naming its cause.
TEST_F(Cli, IndicatorsRefuseNonFiniteResults) {
  write("f.csv", "f1,f2\n0,1\n1,0\n");
  // A reference point beyond the stated range is refused as it is parsed; one inside the range
  // whose box still overflows is refused by the finiteness check.
  expect_input_error("indicators --front " + path("f.csv") + " --reference 1e308,1e308",
                     "--reference: 1e308 is outside");
  expect_input_error("indicators --front " + path("f.csv") + " --reference 1e300,1e300",
                     "--reference 1e300,1e300");
  write("big.csv", "f1,f2\n-1e308,1e308\n1e308,-1e308\n");
  expect_input_error("indicators --front " + path("big.csv"), path("big.csv"));
  expect_input_error("indicators --front " + path("big.csv") + " --json", "not finite");
  // With a problem, a distance indicator that overflows is refused the same way.
  write("far.csv", "f1,f2\n5e299,5e299\n");
  expect_input_error(
      "indicators --front " + path("far.csv") + " --problem zdt1 --reference " + "1e300,1e300",
      "not finite");
}

TEST_F(Cli, EvaluateMatchesTheLibrary) {
  auto p = make_benchmark("zdt1");
  std::string named = "# decision vectors\n";
  for (std::size_t i = 0; i < 30; ++i) named += name(i ? ",x" : "x", 29 - i);
  named += "\n";
  std::string plain;  // 30 columns, unnamed
  for (std::size_t i = 0; i < 30; ++i) plain += name(i ? ",v" : "v", i);
  plain += "\n";
  std::vector<Vector> xs{Vector(30, 0.0), Vector(30, 0.5), Vector(30, 1.0)};
  xs[1][0] = 0.25;
  for (auto& x : xs) {
    for (std::size_t i = 0; i < 30; ++i) {
      if (i) {
        named += ",";
        plain += ",";
      }
      named += format_double(x[29 - i]);  // reversed column order
      plain += format_double(x[i]);
    }
    named += "\n";
    plain += "\n";
  }
  write("named.csv", named);
  write("plain.csv", plain);
  for (const char* in : {"named.csv", "plain.csv"}) {
    const Outcome r = run("evaluate --problem zdt1 --in " + path(in) + " --out " + path("f.csv") +
                          " --json --force");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["rows"], 3);
    const CsvTable t = read_csv(path("f.csv"));
    EXPECT_EQ(t.comment_value("objectives"), "f1:min,f2:min");
    ASSERT_EQ(t.rows.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      const auto f = p->evaluate(xs[k]).objectives;
      EXPECT_EQ(t.number(k, 0), f[0]) << in;
      EXPECT_EQ(t.number(k, 1), f[1]) << in;
    }
  }
  // The output feeds the indicators command directly.
  EXPECT_EQ(run("indicators --front " + path("f.csv") + " --problem zdt1").code, 0);
}

// Issue 11: a file of numbers only has no header; every row is a decision vector (before, the
// first was taken for a header and "evaluated 2 decision vectors" of 3).
TEST_F(Cli, EvaluateReadsEveryRowOfAHeaderlessFile) {
  auto p = make_benchmark("zdt1");
  std::string text;
  for (double v : {0.0, 0.5, 1.0}) {
    for (std::size_t i = 0; i < 30; ++i) {
      if (i) text += ',';
      text += format_double(i ? v : 0.25);
    }
    text += "\n";
  }
  write("plain.csv", text);
  const std::string cmd = "evaluate --problem zdt1 --in " + path("plain.csv") + " --out ";
  const Outcome r = run(cmd + path("f.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::HasSubstr("read 3 rows of " + path("plain.csv")));
  EXPECT_THAT(r.out, ::testing::HasSubstr("evaluated 3 decision vectors"));
  const CsvTable t = read_csv(path("f.csv"));
  ASSERT_EQ(t.rows.size(), 3u);
  Vector x(30, 0.0);
  x[0] = 0.25;
  EXPECT_EQ(t.number(0, 1), p->evaluate(x).objectives[1]);  // the first row is data
  // The row width must be the problem's dimension.
  write("narrow.csv", "0.1,0.2\n0.3,0.4\n");
  expect_input_error(
      "evaluate --problem zdt1 --in " + path("narrow.csv") + " --out " + path("g.csv"),
      "expected 30");
  // A front file's gene columns x.x0..x.x29 are read by name, in any order.
  std::string genes, row;
  for (std::size_t i = 0; i < 30; ++i) {
    genes += name(i ? ",x.x" : "x.x", 29 - i);
    row += i ? ",0" : "0";
  }
  write("genes.csv", "individual," + genes + "\n7," + row.substr(0, row.size() - 1) + "0.25\n");
  const Outcome g =
      run("evaluate --problem zdt1 --in " + path("genes.csv") + " --out " + path("h.csv"));
  ASSERT_EQ(g.code, 0) << g.err;
  EXPECT_EQ(read_csv(path("h.csv")).number(0, 1), p->evaluate(x).objectives[1]);
}

TEST_F(Cli, EvaluateRejectsBadInput) {
  write("short.csv", "x0,x1\n0.1,0.2\n");
  expect_input_error(
      "evaluate --problem zdt1 --in " + path("short.csv") + " --out " + path("f.csv"),
      "needs 30 decision variables");
  std::string header, row_nan, row_out;
  for (std::size_t i = 0; i < 10; ++i) {
    header += name(i ? ",x" : "x", i);
    row_nan += i == 3 ? ",nan" : (i ? ",0" : "0");
    row_out += i == 4 ? ",5.5" : (i ? ",0" : "0");  // ZDT4 x4 in [-5, 5]
  }
  write("nan.csv", header + "\n" + row_nan + "\n");
  write("out.csv", header + "\n" + row_out + "\n");
  expect_input_error("evaluate --problem zdt4 --in " + path("nan.csv") + " --out " + path("f.csv"),
                     "column 'x3'");
  expect_input_error("evaluate --problem zdt4 --in " + path("out.csv") + " --out " + path("f.csv"),
                     "outside the bounds [-5, 5]");
  expect_input_error("evaluate --problem zdt7 --in " + path("out.csv") + " --out " + path("f.csv"),
                     "'zdt7'");
  const std::string before = read("out.csv");
  expect_input_error(
      "evaluate --problem zdt4 --in " + path("out.csv") + " --out " + path("out.csv"),
      "refusing to overwrite");
  EXPECT_EQ(read("out.csv"), before);
  EXPECT_FALSE(fs::exists(path("f.csv")));
}

}  // namespace
}  // namespace gaitlab
