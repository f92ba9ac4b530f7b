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
  EXPECT_EQ(run("truefront --problem dtlz2 --objectives 4 --points 50 --out " + path("d.csv")).code,
            0);
  EXPECT_EQ(read_csv(path("d.csv")).columns.size(), 4u);
  expect_input_error("truefront --problem nope --points 10 --out " + path("x.csv"), "'nope'");
  expect_input_error("truefront --problem zdt1 --points 0 --out " + path("x.csv"), "--points");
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
  expect_input_error("indicators" + front + " --objectives 3", "--objectives 3 needs --problem");
  for (const char* cmd : {"indicators", "evaluate", "truefront"}) {
    const Outcome help = run(std::string(cmd) + " --help");
    EXPECT_EQ(help.code, 0) << cmd;
    EXPECT_THAT(help.out, ::testing::HasSubstr("--json")) << cmd;
  }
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
    const Outcome r =
        run("evaluate --problem zdt1 --in " + path(in) + " --out " + path("f.csv") + " --json");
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
