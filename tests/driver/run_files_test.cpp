#include "driver/run_files.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <tuple>

#include "core/error.hpp"
#include "tests/temp_path.hpp"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

// Two genes, objectives "speed" (max, m/s) and "cost" (min, J), metrics "slip_ratio", "forward_m".
class Toy : public Problem {
 public:
  explicit Toy(std::size_t objectives = 2) : m_(objectives) {}
  std::string name() const override { return "toy"; }
  std::size_t dimension() const override { return 2; }
  Vector lower() const override { return {-1, -1}; }
  Vector upper() const override { return {1, 1}; }
  std::vector<std::string> variable_names() const override { return {"stride_m", "period_s"}; }
  std::vector<ObjectiveInfo> objectives() const override {
    std::vector<ObjectiveInfo> all = {{"speed", Sense::maximise, "m/s"},
                                      {"cost", Sense::minimise, "J"}};
    all.resize(m_);
    return all;
  }
  std::vector<std::string> metric_names() const override { return {"slip_ratio", "forward_m"}; }
  Evaluation evaluate(const Vector& x) const override {
    Evaluation e;
    e.objectives = {x[0], x[1]};
    e.objectives.resize(m_);
    return e;
  }

 private:
  std::size_t m_;
};

Individual ind(Vector x, Vector f, bool feasible = true, std::string reason = "",
               double violation = 0, Vector metrics = {0.5, 1.5}) {
  Individual i;
  i.x = std::move(x);
  i.eval.objectives = std::move(f);
  i.eval.feasible = feasible;
  i.eval.reason = std::move(reason);
  i.eval.violation = violation;
  i.eval.metrics = std::move(metrics);
  return i;
}

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

void expect_bit_identical(const Population& a, const Population& b) {
  ASSERT_EQ(a.size(), b.size());
  auto same = [](const Vector& u, const Vector& v) {
    if (u.size() != v.size()) return false;
    for (std::size_t i = 0; i < u.size(); ++i)
      if (bits(u[i]) != bits(v[i]) && !(std::isnan(u[i]) && std::isnan(v[i]))) return false;
    return true;
  };
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("individual " + std::to_string(i));
    EXPECT_TRUE(same(a[i].x, b[i].x));
    EXPECT_TRUE(same(a[i].eval.objectives, b[i].eval.objectives));
    EXPECT_TRUE(same(a[i].eval.metrics, b[i].eval.metrics));
    EXPECT_EQ(a[i].eval.feasible, b[i].eval.feasible);
    EXPECT_EQ(bits(a[i].eval.violation), bits(b[i].eval.violation));
    EXPECT_EQ(a[i].eval.reason, b[i].eval.reason);
  }
}

// Values chosen to break a writer that is not round-trip exact.
Population awkward() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {
      ind({0.1 + 0.2, -0.0}, {1.0 / 3.0, 2.0 / 3.0}),
      ind({std::numeric_limits<double>::denorm_min(), 1e308}, {-1e-300, 123456789.125}),
      ind({std::nextafter(1.0, 2.0), -std::numeric_limits<double>::max()}, {nan, INFINITY}, false,
          " fell over, at t=1.5 s; 100% sure\nsecond line ", 0.25, {-nan, 2.0}),
      ind({0.5, 0.5}, {}, false, "threw, so nothing recorded", 1.0, {}),  // Evaluator's error path
      ind({0.25, -0.75}, {0.0, -INFINITY}, true, "", 0.0, {0.125}),       // one metric missing
  };
}

fs::path temp_file(const std::string& name) {
  return gaitlab::testing::temp_path(name);
}

void write(const fs::path& f, const std::string& text) {
  std::ofstream(f, std::ios::binary | std::ios::trunc) << text;
}

TEST(RunFiles, PopulationRoundTripIsBitIdentical) {
  Toy p;
  const Population pop = awkward();
  const std::string text = population_csv(p, pop, 12);
  std::size_t generation = 0;
  const Population back = parse_population_csv(p, text, "mem", generation);
  EXPECT_EQ(generation, 12u);
  expect_bit_identical(pop, back);
  EXPECT_EQ(population_csv(p, back, 12), text);  // and rewriting gives the same bytes
  const fs::path f = temp_file("pop.csv");
  write(f, text);
  std::size_t g2 = 0;
  expect_bit_identical(pop, read_population_csv(p, f.string(), g2));
}

TEST(RunFiles, PopulationHeaderNamesGenesObjectivesMetricsAndUnits) {
  Toy p;
  const CsvTable t = [&] {
    const fs::path f = temp_file("header.csv");
    write(f, population_csv(p, awkward(), 0));
    return read_csv(f.string());
  }();
  EXPECT_EQ(t.columns, (std::vector<std::string>{
                           "generation", "individual", "x.stride_m", "x.period_s", "speed", "cost",
                           "m.slip_ratio", "m.forward_m", "feasible", "violation", "reason"}));
  EXPECT_EQ(t.comment_value("objectives"), "speed:max,cost:min");
  EXPECT_EQ(t.comment_value("objective speed"), "maximise, unit m/s");
  EXPECT_EQ(t.comment_value("objective cost"), "minimise, unit J");
  EXPECT_EQ(t.rows.size(), 5u);
}

TEST(RunFiles, PopulationOfAnotherProblemOrMalformedIsRejected) {
  Toy two, one(1);
  std::size_t g = 0;
  const std::string text = population_csv(two, awkward(), 3);
  try {
    parse_population_csv(one, text, "pop.csv", g);
    FAIL() << "accepted another problem's columns";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("columns do not match problem 'toy'"), std::string::npos)
        << e.what();
  }
  auto rejects = [&](const std::string& from, const std::string& to, const std::string& says) {
    std::string bad = text;
    const auto at = bad.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    bad.replace(at, from.size(), to);
    try {
      parse_population_csv(two, bad, "pop.csv", g);
      ADD_FAILURE() << "accepted " << to;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  rejects("\n3,1,", "\n4,1,", "generation 4");
  rejects("\n3,1,", "\n3,2,", "individual should be 1");
  rejects("\n3,0,0.30000000000000004", "\n3,0,0.3x", "not a number");
  rejects(",1,0,\n3,1,", ",yes,0,\n3,1,", "feasible must be 1 or 0");
  rejects("\n3,0,", "\n3,0,,", "fields, header has");
  EXPECT_THROW(parse_population_csv(two, "# nothing\n", "pop.csv", g), InputError);
}

TEST(RunFiles, EscapedFieldsRoundTrip) {
  for (const std::string s :
       {"", "plain", "a,b", "100%", "%2C literal", " edge ", "l1\nl2\r\n", ",,,", "  "}) {
    const std::string e = escape_field(s);
    EXPECT_EQ(e.find(','), std::string::npos) << s;
    EXPECT_EQ(e.find('\n'), std::string::npos) << s;
    if (!e.empty()) {
      EXPECT_NE(e.front(), ' ') << s;
      EXPECT_NE(e.back(), ' ') << s;
    }
    EXPECT_EQ(unescape_field(e), s);
  }
  EXPECT_THROW(unescape_field("bad %ZZ"), InputError);
}

TEST(RunFiles, StateTomlRoundTrip) {
  CheckpointState s;
  s.generation = 41;
  s.evaluations = 123456789012;
  s.seed = std::numeric_limits<std::uint64_t>::max();  // beyond TOML's signed integers
  s.optimiser = "nsga2";
  s.problem = "steve_walk";
  s.rng_state = "1 2 3 18446744073709551615 5";
  s.population_hash = content_hash("abc");
  s.elapsed_s = 12.5;
  s.config_text = "[ga]\nname = \"thesis \\\"GA\\\"\"\n\tpath = 'C:\\dir'\n# ünïcode ✓\n'''\n";
  const CheckpointState b = parse_state_toml(state_toml(s), "state.toml");
  EXPECT_EQ(b.generation, s.generation);
  EXPECT_EQ(b.evaluations, s.evaluations);
  EXPECT_EQ(b.seed, s.seed);
  EXPECT_EQ(b.optimiser, s.optimiser);
  EXPECT_EQ(b.problem, s.problem);
  EXPECT_EQ(b.rng_state, s.rng_state);
  EXPECT_EQ(b.population_hash, s.population_hash);
  EXPECT_EQ(b.elapsed_s, s.elapsed_s);
  EXPECT_EQ(b.config_text, s.config_text);
}

TEST(RunFiles, StateTomlErrorsNameTheKey) {
  CheckpointState s;
  s.rng_state = "1";
  const std::string good = state_toml(s);
  auto message = [](const std::string& text) {
    try {
      parse_state_toml(text, "state.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message(good), "accepted");
  std::string no_seed = good;
  no_seed.erase(no_seed.find("seed ="),
                no_seed.find('\n', no_seed.find("seed =")) - no_seed.find("seed =") + 1);
  EXPECT_NE(message(no_seed).find("'seed' is missing"), std::string::npos) << message(no_seed);
  std::string twice = good;  // a key given twice
  twice.insert(twice.find("generation ="), "generation = 3\n");
  EXPECT_NE(message(twice).find("not valid TOML"), std::string::npos) << message(twice);
  std::string negative = good;
  negative.replace(negative.find("generation = 0"), 14, "generation = -2");
  EXPECT_NE(message(negative).find("'generation'"), std::string::npos) << message(negative);
  // A float is not an integer, however large (found by checkpoint_fuzz: toml++ cast 1e25 to
  // int64 unchecked, which is undefined behaviour).
  for (auto v : {"1e25", "3.0"}) {
    std::string as_float = good;
    as_float.replace(as_float.find("generation = 0"), 14, std::string("generation = ") + v);
    EXPECT_NE(message(as_float).find("'generation' is missing or not a non-negative integer"),
              std::string::npos)
        << message(as_float);
  }
  EXPECT_NE(message(good.substr(0, good.size() / 2)).find("state.toml"), std::string::npos);
}

TEST(RunFiles, StateTomlChecksumsNameAnEditedField) {
  CheckpointState s;
  s.generation = 4;
  s.evaluations = 50;
  s.seed = 3;
  s.optimiser = "ga";
  s.problem = "zdt1";
  s.rng_state = "12 34";
  s.population_hash = "0123456789abcdef";
  s.config_text = "a = 1\n";
  s.history = {{"best", "aaaa"}};
  s.population_columns = {{"x0", "bbbb"}};
  const std::string good = state_toml(s);
  EXPECT_NO_THROW(parse_state_toml(good, "state.toml"));
  for (auto [from, to, key] : {std::tuple{"evaluations = 50", "evaluations = 51", "evaluations"},
                               {"optimiser = \"ga\"", "optimiser = \"gb\"", "optimiser"},
                               {"rng_state = \"12 34\"", "rng_state = \"12 35\"", "rng_state"},
                               {"best = \"aaaa\"", "best = \"aaab\"", "history"},
                               {"x0 = \"bbbb\"", "x0 = \"bbbc\"", "population_columns"}}) {
    std::string edited = good;
    ASSERT_NE(edited.find(from), std::string::npos) << from << "\n" << good;
    edited.replace(edited.find(from), std::string(from).size(), to);
    try {
      parse_state_toml(edited, "state.toml");
      ADD_FAILURE() << "accepted an edited " << key;
    } catch (const InputError& e) {
      EXPECT_NE(
          std::string(e.what()).find(std::string("'") + key + "' does not match its checksum"),
          std::string::npos)
          << e.what();
    }
  }
}

TEST(RunFiles, ColumnChecksumsArePerColumn) {
  const CsvTable a = parse_csv("x,y\n1,2\n3,4\n", "a");
  const CsvTable b = parse_csv("x,y\n1,2\n3,5\n", "b");
  const auto ca = column_checksums(a), cb = column_checksums(b);
  EXPECT_EQ(ca.at("x"), cb.at("x"));
  EXPECT_NE(ca.at("y"), cb.at("y"));
  EXPECT_EQ(ca.at("x"), content_hash("1\n3\n"));
}

TEST(RunFiles, ContentHashIsFnv1a64) {
  // Published FNV-1a 64-bit test vectors.
  EXPECT_EQ(content_hash(""), "cbf29ce484222325");
  EXPECT_EQ(content_hash("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(content_hash("foobar"), "85944171f73967e8");
  EXPECT_NE(content_hash("0.5,1"), content_hash("0.5,2"));
}

TEST(RunFiles, NondominatedFeasibleRespectsSensesAndFeasibility) {
  Toy p;  // speed maximised, cost minimised
  const Population pop = {
      ind({0, 0}, {1.0, 1.0}),                      // 0: front (slow, cheap)
      ind({0, 0}, {2.0, 3.0}),                      // 1: front
      ind({0, 0}, {1.5, 3.5}),                      // 2: dominated by 1
      ind({0, 0}, {3.0, 5.0}),                      // 3: front (fast, dear)
      ind({0, 0}, {9.0, 0.0}, false, "fell", 1.0),  // 4: would dominate all, infeasible
      ind({0, 1}, {2.0, 3.0}),  // 5: objectives equal to 1, other genes: neither dominates, kept
      ind({0, 0}, {0.5, 1.0}),  // 6: dominated by 0 (equal cost, slower)
  };
  EXPECT_EQ(nondominated_feasible(p, pop), (std::vector<std::size_t>{0, 1, 3, 5}));
  // front order: best speed first, ties in population order.
  EXPECT_EQ(front_order(p, pop), (std::vector<std::size_t>{3, 1, 5, 0}));
}

TEST(RunFiles, SingleObjectiveFrontOrderIsWholePopulationBestFirst) {
  Toy p(1);  // speed, maximised
  const Population pop = {ind({0, 0}, {1.0}), ind({0, 1}, {5.0}, false, "x", 0.5),
                          ind({0, 2}, {3.0}), ind({0, 3}, {9.0}, false, "y", 0.25),
                          ind({0, 4}, {2.0}), ind({0, 5}, {3.0})};
  EXPECT_EQ(front_order(p, pop), (std::vector<std::size_t>{2, 5, 4, 0, 3, 1}));
}

TEST(RunFiles, FrontHasFitnessColumnAndReadsBack) {
  Toy p;
  const Population pop = awkward();
  const std::vector<std::size_t> order = {1, 0, 4};
  const fs::path f = temp_file("front.csv");
  write(f, front_csv(p, pop, order));
  const CsvTable t = read_csv(f.string());
  ASSERT_TRUE(t.has_column("fitness"));
  EXPECT_EQ(t.comment_value("objectives"), "speed:max,cost:min");
  EXPECT_NE(t.comment_value("fitness").find("equals objective speed"), std::string::npos);
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    EXPECT_EQ(t.rows[r][t.column("fitness")], t.rows[r][t.column("speed")]);
  const Population back = read_front_csv(p, f.string());
  expect_bit_identical({pop[1], pop[0], pop[4]}, back);
  // An edited fitness column is caught.
  std::string text = read_file_bytes(f.string());
  const std::string speed = format_double(pop[1].eval.objectives[0]);
  const auto at = text.rfind(speed);  // the fitness cell of the first row comes after speed
  ASSERT_NE(at, std::string::npos);
  text.replace(at, speed.size(), "7");
  write(f, text);
  EXPECT_THROW(read_front_csv(p, f.string()), InputError);
}

// A problem that records fitness itself: no extra column, the metric is it.
class WithFitness : public Toy {
 public:
  std::vector<std::string> metric_names() const override { return {"fitness", "forward_m"}; }
};

TEST(RunFiles, FrontUsesTheProblemsOwnFitness) {
  WithFitness p;
  const auto cols = front_columns(p);
  EXPECT_EQ(std::count(cols.begin(), cols.end(), "m.fitness"), 1);
  EXPECT_EQ(std::count(cols.begin(), cols.end(), "fitness"), 0);
  const std::string text = front_csv(p, awkward(), {0});
  EXPECT_EQ(text.find("# fitness:"), std::string::npos);
  const fs::path f = temp_file("front_fitness.csv");
  write(f, text);
  expect_bit_identical({awkward()[0]}, read_front_csv(p, f.string()));
}

// A gait-like problem: gene `speed` (commanded) and objective `speed` (achieved), objective
// `fitness` and metric `fitness`. Before the x./m. prefixes its front and population files named
// `speed` and `fitness` twice, and readers took the first (the gene) as the objective.
class SameNames : public Problem {
 public:
  std::string name() const override { return "same-names"; }
  std::size_t dimension() const override { return 2; }
  Vector lower() const override { return {0, 0}; }
  Vector upper() const override { return {1, 1}; }
  std::vector<std::string> variable_names() const override { return {"speed", "start.L1.x"}; }
  std::vector<ObjectiveInfo> objectives() const override {
    return {{"speed", Sense::maximise, "m/s"}, {"fitness", Sense::maximise, "1"}};
  }
  std::vector<std::string> metric_names() const override { return {"fitness", "slip_ratio"}; }
  Evaluation evaluate(const Vector& x) const override {
    Evaluation e;
    e.objectives = {x[0] / 2, x[1]};
    e.metrics = {x[1], 0.1};
    return e;
  }
};

TEST(RunFiles, EveryColumnNameIsUniqueAndObjectivesAreThemselves) {
  SameNames p;
  const Population pop = {ind({0.30, 0.7}, {0.15, 0.7}, true, "", 0, {0.7, 0.1}),
                          ind({0.20, 0.9}, {0.10, 0.9}, true, "", 0, {0.9, 0.1})};
  for (const auto& cols : {front_columns(p), population_columns(p)}) {
    std::set<std::string> unique(cols.begin(), cols.end());
    EXPECT_EQ(unique.size(), cols.size());
  }
  const fs::path f = temp_file("front.csv");
  write(f, front_csv(p, pop, {0, 1}));
  const CsvTable t = read_csv(f.string());  // would throw on a repeated name
  EXPECT_EQ(t.comment_value("objectives"), "speed:max,fitness:max");
  EXPECT_EQ(t.number(0, t.column("speed")), 0.15);  // achieved, not the commanded 0.30
  EXPECT_EQ(t.number(0, t.column("x.speed")), 0.30);
  EXPECT_EQ(t.number(1, t.column("m.fitness")), 0.9);
  expect_bit_identical(pop, read_front_csv(p, f.string()));
}

// A front or population in the old layout (gene names unprefixed) is refused in one line naming
// the file, not misread.
TEST(RunFiles, OldLayoutIsRefusedNamingTheFile) {
  Toy p;
  std::string text = population_csv(p, awkward(), 0);
  for (const char* gene : {"stride_m", "period_s"}) {
    const std::string prefixed = std::string("x.") + gene;
    text.replace(text.find("," + prefixed + ",") + 1, prefixed.size(), gene);
  }
  std::size_t g = 0;
  try {
    parse_population_csv(p, text, "old/population.csv", g);
    FAIL() << "read an old-layout population";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'old/population.csv'"), std::string::npos) << what;
    EXPECT_NE(what.find("older gaitlab"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  // The old gait front named `speed` twice: the CSV layer refuses it outright.
  EXPECT_THROW(parse_csv("individual,speed,speed\n0,0.3,0.15\n", "old/front.csv"), InputError);
}

// A front is a set: an individual an optimiser kept twice (same genes, same objectives) appears
// once, the first in population order; same genes with other objectives is another point.
TEST(RunFiles, FrontHoldsEachPointOnce) {
  Toy p;
  const Population pop = {
      ind({0.1, 0.1}, {1.0, 1.0}),  // 0: front
      ind({0.2, 0.2}, {2.0, 3.0}),  // 1: front
      ind({0.1, 0.1}, {1.0, 1.0}),  // 2: copy of 0
      ind({0.2, 0.2}, {2.0, 3.0}),  // 3: copy of 1
      ind({0.2, 0.2}, {3.0, 5.0}),  // 4: same genes as 1, other objectives (noisy): a point
      ind({0.1, 0.1}, {1.0, 1.0}),  // 5: copy of 0
  };
  EXPECT_EQ(nondominated_feasible(p, pop), (std::vector<std::size_t>{0, 1, 4}));
  EXPECT_EQ(front_order(p, pop), (std::vector<std::size_t>{4, 1, 0}));
  Toy single(1);
  EXPECT_EQ(front_order(single, pop), (std::vector<std::size_t>{4, 1, 0}));
  const std::string text = front_csv(p, pop, front_order(p, pop));
  const fs::path f = temp_file("front.csv");
  write(f, text);
  EXPECT_EQ(read_csv(f.string()).rows.size(), 3u);
}

TEST(RunFiles, HistoryRowFiguresAndRoundTrip) {
  Toy max_first;  // speed maximised
  const Population pop = {ind({0, 0}, {1.0, 0}), ind({0, 0}, {4.0, 0}),
                          ind({0, 0}, {100.0, 0}, false, "fell", 1), ind({0, 0}, {2.0, 0}),
                          ind({0, 0}, {3.0, 0})};
  const HistoryRow r = history_row(max_first, pop, 5, 40, 1.25);
  EXPECT_EQ(r.best, 4.0);    // infeasible 100 ignored
  EXPECT_EQ(r.median, 2.5);  // of 1,2,3,4
  EXPECT_EQ(r.feasible_count, 4u);
  Toy min_first(1);
  class MinToy : public Toy {
   public:
    std::vector<ObjectiveInfo> objectives() const override {
      return {{"cost", Sense::minimise, "J"}};
    }
  } min_toy;
  const Population odd = {ind({0, 0}, {3.0}), ind({0, 0}, {1.0}), ind({0, 0}, {7.0})};
  EXPECT_EQ(history_row(min_toy, odd, 0, 3, 0).best, 1.0);
  EXPECT_EQ(history_row(min_toy, odd, 0, 3, 0).median, 3.0);
  const HistoryRow none = history_row(min_first, {ind({0, 0}, {1.0}, false, "x", 1)}, 1, 2, 0);
  EXPECT_TRUE(std::isnan(none.best));
  EXPECT_TRUE(std::isnan(none.median));
  EXPECT_EQ(none.feasible_count, 0u);

  const fs::path f = temp_file("history.csv");
  write(f, history_csv(max_first, {r, none}));
  const auto back = read_history_csv(f.string());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].generation, 5u);
  EXPECT_EQ(back[0].evaluations, 40u);
  EXPECT_EQ(back[0].best, 4.0);
  EXPECT_EQ(back[0].median, 2.5);
  EXPECT_EQ(back[0].elapsed_s, 1.25);
  EXPECT_TRUE(std::isnan(back[1].best));
  const CsvTable t = read_csv(f.string());
  EXPECT_NE(t.comment_value("best").find("[m/s]"), std::string::npos);
  EXPECT_NE(t.comment_value("best").find("maximum"), std::string::npos);
}

TEST(RunFiles, HistoryFileBuiltRowByRowEqualsTheWholeFileAndItsChecksums) {
  Toy p;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<HistoryRow> rows = {{0, 10, 1.0 / 3.0, 0.25, 10, 0.015625},
                                        {1, 20, nan, nan, 0, 1e-300},
                                        {2, 25, -0.0, 123456789.125, 7, 2.5}};
  HistoryFile file(p);
  EXPECT_EQ(file.text(), history_csv(p, {}));
  EXPECT_EQ(file.checksums(), history_checksums({}));
  std::vector<HistoryRow> so_far;
  for (const HistoryRow& r : rows) {
    file.add(r);
    so_far.push_back(r);
    EXPECT_EQ(file.text(), history_csv(p, so_far));
    EXPECT_EQ(file.checksums(), history_checksums(so_far));
  }
  EXPECT_NE(history_checksums(so_far), history_checksums({rows[0], rows[1]}));
}

TEST(RunFiles, PopulationTableIsTheCsvAndHashesLikeItsParsedText) {
  Toy p;
  const Population pop = awkward();
  const CsvTable t = population_table(p, pop, 4);
  const std::string text = population_csv(p, pop, 4);
  EXPECT_EQ(t.to_string(), text);
  const auto sums = column_checksums(t);
  EXPECT_EQ(sums, column_checksums(parse_csv(text, "mem")));
  EXPECT_EQ(sums.size(), population_columns(p).size());
}

TEST(RunFiles, ReadFileBytesNamesAMissingFile) {
  try {
    read_file_bytes(temp_file("does_not_exist").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist"), std::string::npos);
  }
}

}  // namespace
}  // namespace gaitlab
