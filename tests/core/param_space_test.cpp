#include "core/param_space.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "core/paths.hpp"
#include "tests/temp_path.hpp"

using namespace gaitlab;

namespace {
std::string write(const std::string& name, const std::string& text) {
  const auto path = gaitlab::testing::temp_path(name);
  std::ofstream(path) << text;
  return path.string();
}
const std::vector<std::string> kKnown{"a", "b", "leg.A.x", "leg.B.x", "n"};
ParamSpace load(const std::string& text) {
  return ParamSpace::load(write("t.toml", text), [](const std::string&) { return 0.5; }, kKnown,
                          {"A", "B"});
}
}  // namespace

TEST(ParamSpace, ParsesTextWithTheFileRules) {
  const auto s =
      ParamSpace::parse("base = \"x\"\n[[parameter]]\nname = \"a\"\nlower = 0\nupper = 1\n", "text",
                        [](const std::string&) { return 0.5; }, kKnown, {"A", "B"});
  EXPECT_EQ(s.source, "text");
  EXPECT_EQ(s.names(), std::vector<std::string>{"a"});
  // Found by tests/fuzz/space_fuzz's seeds: toml++ 3.3 has undefined behaviour on a non-ASCII
  // character outside a string; the guard names the line instead.
  try {
    ParamSpace::parse("[[parameter]]\nname = \"a\"\nlower = 0\nupper = 1 \xc3\xa9\n", "text",
                      [](const std::string&) { return 0.5; }, kKnown, {"A", "B"});
    ADD_FAILURE() << "accepted a non-ASCII character after a value";
  } catch (const InputError& e) {
    EXPECT_STREQ(
        e.what(),
        "parameter space 'text': line 4: a non-ASCII character outside a string or comment");
  }
}

TEST(ParamSpace, ExpandsPerLegGenesAndKeepsFixedOnesOut) {
  const auto s = load(R"(
[[parameter]]
name = "a"
lower = 0
upper = 1
[[parameter]]
name = "leg.x"
per_leg = true
relative = true
lower = -0.25
upper = 0.25
[[parameter]]
name = "b"
lower = 0
upper = 2
free = false
default = 1.5
[[parameter]]
name = "n"
type = "int"
lower = 0
upper = 10
default = 3
)");
  EXPECT_EQ(s.names(), (std::vector<std::string>{"a", "leg.A.x", "leg.B.x", "n"}));
  EXPECT_EQ(s.lower(), (Vector{0, 0.25, 0.25, 0}));
  EXPECT_EQ(s.upper(), (Vector{1, 0.75, 0.75, 10}));
  EXPECT_EQ(s.integer(), (std::vector<bool>{false, false, false, true}));
  const auto d = s.decode({0.1, 0.3, 0.7, 6.6});
  EXPECT_EQ(d.at("b"), 1.5);  // fixed at its default
  EXPECT_EQ(d.at("n"), 7.0);  // integer genes decode rounded
  EXPECT_THROW(s.decode({0.1, 0.3, 0.7}), InputError);
  EXPECT_THROW(s.decode({NAN, 0.3, 0.7, 1}), InputError);
  EXPECT_THROW(s.decode({1.1, 0.3, 0.7, 1}), InputError);
  EXPECT_EQ(s.encode(d), (Vector{0.1, 0.3, 0.7, 7.0}));
}

TEST(ParamSpace, RefusesABoundWithNoExactDouble) {
  // Found by space_fuzz: an integer bound past 2^53 has no exact double and crashed the parser.
  try {
    load("[[parameter]]\nname = \"a\"\nlower = 0x7fffffffffffffff\nupper = 1\n");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a: 'lower' is not representable as a double"),
              std::string::npos)
        << e.what();
  }
}

TEST(ParamSpace, ReportsEveryProblemInOneError) {
  try {
    load(R"(
[[parameter]]
name = "a"
lower = 1
upper = 0
[[parameter]]
name = "b"
lower = 0
upper = 1
default = 3
[[parameter]]
name = "a"
lower = 0
upper = 1
[[parameter]]
name = "zzz"
lower = 0
upper = 1
[[parameter]]
name = "n"
type = "complex"
lower = 0
upper = 1
)");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("5 problems"), std::string::npos) << m;
    EXPECT_NE(m.find("a: lower 1 > upper 0"), std::string::npos) << m;
    EXPECT_NE(m.find("b: default 3 outside [0, 1]"), std::string::npos) << m;
    EXPECT_NE(m.find("a: duplicate parameter"), std::string::npos) << m;
    EXPECT_NE(m.find("zzz: unknown parameter name"), std::string::npos) << m;
    EXPECT_NE(m.find("n: type must be 'float' or 'int', got 'complex'"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;  // one line: the CLI prints it as is
  }
}

// A key of the wrong TOML type is an error naming file, parameter and key, never its default:
// `free = 0` once made a fixed parameter free, `type = 5` made an int parameter a float.
TEST(ParamSpace, RejectsKeysOfTheWrongType) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"type = 5", "a: 'type' must be a string"},
      {"free = 0", "a: 'free' must be true or false"},
      {"per_leg = \"yes\"", "a: 'per_leg' must be true or false"},
      {"relative = 1", "a: 'relative' must be true or false"},
      {"default = true", "a: 'default' must be a number"},
      {"default = \"0.5\"", "a: 'default' must be a number"},
  };
  for (const auto& [line, what] : cases) {
    const std::string path = write("typed.toml",
                                   "[[parameter]]\nname = \"a\"\nlower = 0\n"
                                   "upper = 1\n" +
                                       line + "\n");
    try {
      ParamSpace::load(path, [](const std::string&) { return 0.5; }, kKnown, {"A", "B"});
      ADD_FAILURE() << line << ": no error";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(what), std::string::npos) << line << ": " << m;
      EXPECT_NE(m.find(path), std::string::npos) << line << ": " << m;
    }
  }
  EXPECT_THROW(load("base = 3\n[[parameter]]\nname = \"a\"\nlower = 0\nupper = 1\n"), InputError);
  EXPECT_THROW(load("[[parameter]]\nname = 7\nlower = 0\nupper = 1\n"), InputError);
}

TEST(ParamSpace, RejectsMalformedAndMissingFiles) {
  EXPECT_THROW(load("[[parameter]\nname="), InputError);
  EXPECT_THROW(load("x = 1\n"), InputError);
  EXPECT_THROW(ParamSpace::load("/nonexistent.toml", [](auto&) { return 0.0; }, kKnown, {}),
               InputError);
}

TEST(ParamSpace, DescribesAShippedSpaceFromTheDataRootAndAnyOtherAsGiven) {
  // A run's stored configuration holds describe(): it must not name the folder the tree or the
  // install lies in, or a run would not resume from another clone or under an installed gaitlab.
  const std::string text = "base = \"x\"\n[[parameter]]\nname = \"a\"\nlower = 0\nupper = 1\n";
  auto defaults = [](const std::string&) { return 0.5; };
  const auto shipped = ParamSpace::parse(text, data_root().dir + "/robots/steve/spaces/t.toml",
                                         defaults, kKnown, {"A", "B"});
  EXPECT_EQ(shipped.describe().rfind("source = \"robots/steve/spaces/t.toml\"\n", 0), 0u)
      << shipped.describe();
  const auto other = ParamSpace::parse(text, "/elsewhere/t.toml", defaults, kKnown, {"A", "B"});
  EXPECT_EQ(other.describe().rfind("source = \"/elsewhere/t.toml\"\n", 0), 0u);
  // Only the name differs: the genes are described alike.
  EXPECT_EQ(shipped.describe().substr(shipped.describe().find('\n')),
            other.describe().substr(other.describe().find('\n')));
}
