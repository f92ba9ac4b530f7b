#include "core/toml_guard.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/paths.hpp"

using namespace gaitlab;

// The inputs tests/fuzz/params_fuzz found: toml++ 3.3 reaches __builtin_unreachable on them
// (U+00A7, U+00E9 outside a string, or after a line-ending backslash in a multi-line string).
TEST(TomlGuard, RejectsNonAsciiWhereTomlppTestsForWhitespace) {
  EXPECT_EQ(toml_unsafe_text("speed = 0.05\xc3\xa9\n"),
            "line 1: a non-ASCII character outside a string or comment");
  EXPECT_EQ(toml_unsafe_text("a = 1\nb = 2 \xc2\xa7\n"),
            "line 2: a non-ASCII character outside a string or comment");
  EXPECT_EQ(toml_unsafe_text("\xcc\xaa"),
            "line 1: a non-ASCII character outside a string or comment");
  EXPECT_EQ(toml_unsafe_text("s = \"\"\"\\\n\xc2\xa7\"\"\"\n"),
            "line 2: a non-ASCII character after a backslash in a multi-line string");
  EXPECT_EQ(toml_unsafe_text("s = \"\"\"a\\ \n\n  \xc3\xa9\"\"\"\n"),
            "line 3: a non-ASCII character after a backslash in a multi-line string");
  // A quote inside a bare token opens no string: toml++ reads on through it (found second).
  EXPECT_EQ(toml_unsafe_text("speed =0\"\"\"6\xc3\xa9"
                             "des\n"),
            "line 1: a non-ASCII character outside a string or comment");
  EXPECT_FALSE(toml_unsafe_text("a = x'\xc3\xa9'\n").empty());
  // Nor a quote after '=' inside a value token (found third): `0*="` is one token to toml++.
  EXPECT_EQ(toml_unsafe_text("k = 0*=\"\xc3\xa9\"\n"),
            "line 1: a non-ASCII character outside a string or comment");
  EXPECT_FALSE(toml_unsafe_text("a = [\n  0=\"\xc3\xa9\"]\n").empty());
  // Keys and values without spaces, in arrays and inline tables, are still read as strings.
  EXPECT_EQ(toml_unsafe_text(
                "k=\"\xc3\xa9\"\na = [\n \"\xc3\xa9\", '\xc2\xa7']\nt = { b = \"\xc3\xa9\" }\n"),
            "");
  // A quoted part of a dotted key is a string too (found fourth): `"mm&.&x = "` is a key to
  // toml++, so the U+FCBF after it is outside any string.
  EXPECT_EQ(toml_unsafe_text("\"\".\"mm\".\"mm&.&x = \"\xef\xb2\xbf"
                             "1n'\"\n"),
            "line 1: a non-ASCII character outside a string or comment");
  // A string that ended: what follows is outside it again.
  EXPECT_FALSE(toml_unsafe_text("s = \"a\\\"b\" \xc3\xa9\n").empty());
  EXPECT_FALSE(toml_unsafe_text("s = '''a''''' \xc3\xa9\n").empty());
}

TEST(TomlGuard, AcceptsNonAsciiInStringsAndComments) {
  EXPECT_EQ(toml_unsafe_text("# 90\xc2\xb0 turn\n"), "");
  EXPECT_EQ(toml_unsafe_text("d = \"caf\xc3\xa9 \\\" \xc2\xa7\"\n"), "");
  EXPECT_EQ(toml_unsafe_text("d = 'caf\xc3\xa9'\n\"\xc3\xa9\" = 1\n"), "");
  EXPECT_EQ(toml_unsafe_text("a.\"\xc3\xa9\".'\xc2\xa7' = 1\n"), "");  // quoted dotted-key parts
  EXPECT_EQ(toml_unsafe_text("d = \"\"\"\n\xc2\xa7 \\\\ \"\" \xc3\xa9\"\"\"\n"), "");
  EXPECT_EQ(toml_unsafe_text("d = '''\n\\\n\xc2\xa7'''\n"), "");  // no escapes in literal strings
  // The repository's own TOML files pass.
  for (const char* f : {"robots/steve/spaces/basic.toml", "robots/steve/spaces/tripod.toml",
                        "robots/steve/spaces/tripod_free.toml", "robots/steve/gaits/basic.toml",
                        "robots/steve/gaits/tripod.toml"}) {
    std::ifstream in(source_path(f));
    std::stringstream text;
    text << in.rdbuf();
    ASSERT_FALSE(text.str().empty()) << f;
    EXPECT_EQ(toml_unsafe_text(text.str()), "") << f;
  }
}
