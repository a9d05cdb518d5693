// Errors from scenario files must name file, line, key and problem.
#include "sim/toml_reader.hpp"

#include <gtest/gtest.h>

#include <string>

namespace formsim::sim {
namespace {

std::string error_of(const std::string& text, void (*read)(const TableReader&)) {
  try {
    TomlDocument doc = TomlDocument::from_string(text, "test.toml");
    read(doc.root());
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(TomlReader, ReadsValuesAndDefaults) {
  TomlDocument doc = TomlDocument::from_string("a = 1\nb = 2.5\nv = [1, 2.0, 3]\n[t]\ns = \"x\"\n", "test.toml");
  TableReader root = doc.root();
  EXPECT_EQ(root.number("a"), 1.0);
  EXPECT_EQ(root.number("b"), 2.5);
  EXPECT_EQ(root.number("missing", 7.0), 7.0);
  EXPECT_EQ(root.numbers("v", 3), (std::vector<double>{1, 2, 3}));
  TableReader t = root.required_table("t");
  EXPECT_EQ(t.string("s"), "x");
  EXPECT_NO_THROW(t.reject_unknown_keys());
  EXPECT_NO_THROW(root.reject_unknown_keys());
}

TEST(TomlReader, UnknownKeyNamesFileLineAndKey) {
  const std::string msg = error_of("[vehicle]\ninertia = 1\ninertai = 2\n", [](const TableReader& r) {
    TableReader v = r.required_table("vehicle");
    v.number("inertia");
    v.reject_unknown_keys();
  });
  EXPECT_EQ(msg, "test.toml:3: vehicle.inertai: unknown key (did you mean inertia? See scenarios/README.md for the format)");
}

TEST(TomlReader, WrongTypeAndWrongSize) {
  EXPECT_EQ(error_of("x = \"fast\"\n", [](const TableReader& r) { r.number("x"); }),
            "test.toml:1: x: must be a number, got a string");
  EXPECT_EQ(error_of("q = [1, 0, 0]\n", [](const TableReader& r) { r.numbers("q", 4); }),
            "test.toml:1: q: must have 4 elements, has 3");
  EXPECT_EQ(error_of("m = \"x\"\n", [](const TableReader& r) { r.choice("m", {"a", "b"}, "a"); }),
            "test.toml:1: m: \"x\" is not one of \"a\", \"b\"");
}

TEST(TomlReader, MissingRequiredKeyAndSyntaxError) {
  EXPECT_EQ(error_of("[t]\n", [](const TableReader& r) { r.required_table("t").number("need"); }),
            "test.toml:1: t.need: missing (a number is required)");
  const std::string syntax = error_of("a = = 1\n", [](const TableReader&) {});
  EXPECT_EQ(syntax.rfind("test.toml:1: TOML syntax error", 0), 0u) << syntax;
}

TEST(TomlReader, ArrayOfTablesPathsAreIndexed) {
  const std::string msg = error_of("[[vehicle]]\nid = 1\n[[vehicle]]\nid = \"two\"\n", [](const TableReader& r) {
    for (const auto& v : r.tables("vehicle")) v.integer("id");
  });
  EXPECT_EQ(msg, "test.toml:4: vehicle[1].id: must be an integer, got a string");
}

TEST(TomlReader, MissingFileIsAClearError) {
  try {
    TomlDocument::from_file("no-such-dir/none.toml");
    FAIL() << "expected an error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-dir/none.toml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot read"), std::string::npos) << e.what();
  }
}

// GIVEN keys and headers of 100 000 dotted parts (toml++ recursed once per part: a segfault) WHEN read
// THEN a one-line error at line 1, before toml++ sees the text.
TEST(TomlReader, DeepDottedKeysAreRefusedBeforeParsing) {
  std::string parts = "a";
  for (int i = 0; i < 100000; ++i) parts += ".a";
  for (const std::string& text : {parts + " = 1\n", "[" + parts + "]\n", "[[" + parts + "]]\n", "x = {" + parts + " = 1}\n"}) {
    const std::string msg = error_of([&] { TomlDocument::from_string(text, "deep.toml"); });
    EXPECT_EQ(msg, "deep.toml:1: too large or too deep: a dotted key or table header of more than 16 parts");
  }
}

// GIVEN dots in numbers, dates, strings and comments, and a 16-part header WHEN bounded THEN accepted.
TEST(TomlReader, DotsOutsideKeysDoNotCount) {
  const std::string text =
      "x = [1.5, 2.25, 3.0e-3]\nt = 1979-05-27T07:32:00.999Z\ns = \"a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q.r\"\n"
      "m = \"\"\"\n.........................\n\"\"\"\nl = '.................'\n# ....................\n"
      "[a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p]\nq = 1\n";
  EXPECT_FALSE(toml_bounds_problem(text, TomlLimits{}).has_value());
  EXPECT_NO_THROW(TomlDocument::from_string(text, "dots.toml"));
  const auto p = toml_bounds_problem(text + "[a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q]\n", TomlLimits{});
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->line, 11);
}

TEST(TomlReader, TextsOverTheSizeLimitAreRefused) {
  const std::string text = "# " + std::string(2u << 20, 'x') + "\n";
  EXPECT_EQ(error_of([&] { TomlDocument::from_string(text, "big.toml"); }),
            "big.toml: too large or too deep: 2097155 bytes; at most 1048576");
}

// GIVEN an unknown key of 5 MB WHEN reported THEN the message echoes 80 bytes of it and its size.
TEST(TomlReader, LongKeysAreCutInMessages) {
  const std::string key(5u << 20, 'k');
  const std::string msg = error_of([&] {
    TomlDocument doc = TomlDocument::from_string(key + " = 1\n", "long.toml", TomlLimits{8u << 20, 16});
    doc.root().reject_unknown_keys();
  });
  EXPECT_LT(msg.size(), 300u) << msg.substr(0, 300);
  EXPECT_NE(msg.find(std::string(80, 'k') + "... (5242880 bytes): unknown key"), std::string::npos) << msg.substr(0, 300);
  EXPECT_EQ(cut_for_message("\xc3\xa9\xc3\xa9", 3), "\xc3\xa9... (4 bytes)");  // not inside the second é
}

// GIVEN a syntax error that toml++ describes by quoting the input up to a line end (found by
// fuzz/scenario_fuzz) WHEN reported THEN one line, the line end shown as '?'.
TEST(TomlReader, ParserMessagesStayOneLine) {
  const std::string msg = error_of([] { TomlDocument::from_string("a = fals\n", "t.toml"); });
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  EXPECT_NE(msg.find("t.toml:1: TOML syntax error"), std::string::npos) << msg;
}

}  // namespace
}  // namespace formsim::sim
