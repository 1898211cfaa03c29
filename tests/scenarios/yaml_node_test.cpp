#include "rlnav/scenarios/yaml_node.h"

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "error_of.h"
#include "rlnav/io/file_io.h"
#include "scratch_dir.h"

namespace rlnav {
namespace {

YamlNode Root(const std::string& yaml) {
  return YamlDocument::Parse(yaml, "t.yaml").root();
}

// The message of the InputError `fn` throws, or "" if it returns.
template <class Fn>
std::string ErrorOf(Fn fn) {
  return test::ErrorOf<InputError>(fn);
}

// The message of the InputError that parsing `text` as t.yaml throws.
std::string ParseError(const std::string& text) {
  return ErrorOf([&] { YamlDocument::Parse(text, "t.yaml"); });
}

// ParseError(text) computed in a child process that is given `seconds` to answer: a parse that
// does not return (yaml-cpp 0.7's YAML::LoadAll on a stray token, fuzz/regressions/) is reported as
// "(no answer after N s)" and the child killed, instead of hanging the test.
std::string ParseErrorWithin(const std::string& text, int seconds) {
  int fds[2];
  if (::pipe(fds) != 0) return "(pipe failed)";
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(fds[0]);
    const std::string message = ParseError(text);
    const ssize_t written = ::write(fds[1], message.data(), message.size());
    ::_exit(written == static_cast<ssize_t>(message.size()) ? 0 : 1);
  }
  ::close(fds[1]);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  int status = 0;
  while (::waitpid(child, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(child, SIGKILL);
      ::waitpid(child, &status, 0);
      ::close(fds[0]);
      return "(no answer after " + std::to_string(seconds) + " s)";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::string message;
  char buffer[512];
  for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) > 0;)
    message.append(buffer, static_cast<std::size_t>(n));
  ::close(fds[0]);
  return message;
}

TEST(YamlNodeTest, NumbersFollowTheYaml12CoreSchema) {
  struct Case {
    const char* text;
    double value;
  };
  const double inf = std::numeric_limits<double>::infinity();
  for (const Case& c : std::vector<Case>{{"1", 1.0},
                                         {"-2.5e-3", -2.5e-3},
                                         {"+3", 3.0},
                                         {".5", 0.5},
                                         {"1.", 1.0},
                                         {"1E+2", 100.0},
                                         {"0.1", 0.1},
                                         {"-0", -0.0},
                                         {".inf", inf},
                                         {"+.INF", inf},
                                         {"-.Inf", -inf},
                                         {"4.9406564584124654e-324", 5e-324}}) {
    SCOPED_TRACE(c.text);
    const double got = Root(std::string("x: ") + c.text).Require("x").As<double>();
    EXPECT_EQ(got, c.value);
    EXPECT_EQ(std::signbit(got), std::signbit(c.value));
  }
  EXPECT_TRUE(std::isnan(Root("x: .nan").Require("x").As<double>()));
  EXPECT_TRUE(std::isnan(Root("x: .NaN").Require("x").As<double>()));
}

TEST(YamlNodeTest, TextThatIsNotANumberIsRejected) {
  for (const char* text : {"inf", "nan", "-inf", "1e", "1e+", "0x10", "1_000", "1.2.3", "--1",
                           "+-1", "e5", ".", "1 2", "one", "'1'", "\"2\"", "!!str 3"}) {
    SCOPED_TRACE(text);
    const std::string message =
        ErrorOf([&] { Root(std::string("x: ") + text).Require("x").As<double>(); });
    EXPECT_NE(message.find("t.yaml:1:4: x: expected a number, got "), std::string::npos) << message;
  }
  // Not scalars at all: reported at the key.
  EXPECT_EQ(ErrorOf([] { Root("x: ~").Require("x").As<double>(); }),
            "t.yaml:1:1: x: expected a number, got null");
  EXPECT_EQ(ErrorOf([] { Root("x: [1]").Require("x").As<double>(); }),
            "t.yaml:1:1: x: expected a number, got a list of 1 item");
  EXPECT_EQ(ErrorOf([] { Root("x: {a: 1}").Require("x").As<double>(); }),
            "t.yaml:1:1: x: expected a number, got a map");
}

TEST(YamlNodeTest, IntegersAreDecimalWithoutFractionAndFitTheirType) {
  EXPECT_EQ(Root("x: 42").Require("x").As<int>(), 42);
  EXPECT_EQ(Root("x: -7").Require("x").As<int>(), -7);
  EXPECT_EQ(Root("x: +7").Require("x").As<int>(), 7);
  EXPECT_EQ(Root("x: 2147483647").Require("x").As<int>(), 2147483647);
  EXPECT_EQ(Root("x: 9000000000").Require("x").As<long>(), 9000000000L);
  for (const char* text : {"1.0", "1e3", "0x1F", "ten", "\"3\"", "1 000"}) {
    SCOPED_TRACE(text);
    EXPECT_NE(ErrorOf([&] {
                Root(std::string("x: ") + text).Require("x").As<int>();
              }).find("x: expected an integer, got "),
              std::string::npos);
  }
  EXPECT_NE(ErrorOf([] {
              Root("x: 2147483648").Require("x").As<int>();
            }).find("x: expected an integer within the range of int, got '2147483648'"),
            std::string::npos);
}

TEST(YamlNodeTest, BoolsAreTrueOrFalseOnly) {
  EXPECT_TRUE(Root("x: true").Require("x").As<bool>());
  EXPECT_TRUE(Root("x: TRUE").Require("x").As<bool>());
  EXPECT_FALSE(Root("x: False").Require("x").As<bool>());
  for (const char* text : {"yes", "no", "on", "off", "1", "0", "\"true\"", "tRuE"}) {
    SCOPED_TRACE(text);
    EXPECT_NE(ErrorOf([&] {
                Root(std::string("x: ") + text).Require("x").As<bool>();
              }).find("x: expected true or false, got "),
              std::string::npos);
  }
}

TEST(YamlNodeTest, StringsAreAnyScalarButNotNullOrCollections) {
  EXPECT_EQ(Root("x: hello world").Require("x").As<std::string>(), "hello world");
  EXPECT_EQ(Root("x: \"1.5\"").Require("x").As<std::string>(), "1.5");
  EXPECT_EQ(Root("x: 7").Require("x").As<std::string>(), "7");
  EXPECT_EQ(ErrorOf([] { Root("x: ~").Require("x").As<std::string>(); }),
            "t.yaml:1:1: x: expected a string, got null");
  EXPECT_EQ(ErrorOf([] { Root("x: [a]").Require("x").As<std::string>(); }),
            "t.yaml:1:1: x: expected a string, got a list of 1 item");
}

TEST(YamlNodeTest, LocationsPointAtScalarValuesAndAtTheKeyOfEverythingElse) {
  const YamlNode root = Root(
      "a:\n"
      "  b:   12\n"
      "  c:\n"
      "    - 1\n"
      "    - [2, 3]\n"
      "  d:\n"
      "e: {f: x}\n");
  const YamlNode a = root.Require("a");
  EXPECT_EQ(a.path(), "a");
  EXPECT_EQ(a.location().line, 1);
  EXPECT_EQ(a.location().column, 1);
  const YamlNode b = a.Require("b");
  EXPECT_EQ(b.path(), "a.b");
  EXPECT_EQ(b.location().line, 2);
  EXPECT_EQ(b.location().column, 8);
  const YamlNode c = a.Require("c");
  EXPECT_EQ(c.location().line, 3);  // the key, not the first item on line 4
  EXPECT_EQ(c.location().column, 3);
  EXPECT_EQ(c.At(1).path(), "a.c[1]");
  EXPECT_EQ(c.At(1).location().line, 5);
  EXPECT_EQ(c.At(1).location().column, 7);
  EXPECT_EQ(c.At(1).At(1).path(), "a.c[1][1]");
  EXPECT_EQ(c.At(1).At(1).location().column, 11);
  const YamlNode d = a.Require("d");
  EXPECT_TRUE(d.IsNull());
  EXPECT_EQ(d.location().line, 6);  // yaml-cpp marks a null on the next token; the key is better
  EXPECT_EQ(root.Require("e").Require("f").location().column, 8);
}

TEST(YamlNodeTest, DescribeSaysWhatWasFound) {
  const YamlNode root = Root("s: abc\nq: 'abc'\nn: ~\nl: [1, 2]\nm: {a: 1}\nt: !!str 5\n");
  EXPECT_EQ(root.Require("s").Describe(), "'abc'");
  EXPECT_EQ(root.Require("q").Describe(), "a quoted string 'abc'");
  EXPECT_EQ(root.Require("n").Describe(), "null");
  EXPECT_EQ(root.Require("l").Describe(), "a list of 2 items");
  EXPECT_EQ(root.Require("m").Describe(), "a map");
  EXPECT_EQ(root.Require("t").Describe(), "'5' tagged tag:yaml.org,2002:str");
}

TEST(YamlNodeTest, GetOverridesOnlyWhenPresent) {
  const YamlNode root = Root("a: 2.5\n");
  double a = 1.0;
  double b = 7.0;
  EXPECT_TRUE(root.Get("a", &a));
  EXPECT_FALSE(root.Get("b", &b));
  EXPECT_EQ(a, 2.5);
  EXPECT_EQ(b, 7.0);
}

TEST(YamlNodeTest, MapAccessors) {
  const YamlNode root = Root("z: 1\na: 2\nm: 3\n");
  EXPECT_EQ(root.Keys(), (std::vector<std::string>{"z", "a", "m"}));
  EXPECT_TRUE(root.Has("a"));
  EXPECT_FALSE(root.Has("b"));
  EXPECT_FALSE(root.Find("b").has_value());
  EXPECT_EQ(ErrorOf([&] { root.Require("b"); }), "t.yaml:1:1: b: missing required key");
  EXPECT_EQ(ErrorOf([&] {
              root.CheckKeys({"z", "a"});
            }),
            "t.yaml:3:1: m: unknown key (expected one of: z, a)");
  EXPECT_EQ(ErrorOf([&] { root.CheckKeys({"z", "a", "m"}); }), "");
  EXPECT_EQ(ErrorOf([&] { root.FailKey("a", "no good"); }), "t.yaml:2:1: a: no good");
  EXPECT_EQ(ErrorOf([&] { root.Require("z").Keys(); }), "t.yaml:1:4: z: expected a map, got '1'");
}

TEST(YamlNodeTest, ListAccessors) {
  const YamlNode list = Root("l:\n  - 10\n  - 20\n  - 30\n").Require("l");
  EXPECT_EQ(list.size(), 3u);
  std::vector<std::string> paths;
  std::vector<double> values;
  list.ForEachListItem([&](const YamlNode& item, std::size_t index) {
    EXPECT_EQ(item.location().line, static_cast<int>(index) + 2);
    paths.push_back(item.path());
    values.push_back(item.As<double>());
  });
  EXPECT_EQ(paths, (std::vector<std::string>{"l[0]", "l[1]", "l[2]"}));
  EXPECT_EQ(values, (std::vector<double>{10, 20, 30}));
  EXPECT_EQ(list.As<std::vector<double>>(), values);
  EXPECT_EQ(ErrorOf([&] { list.At(3); }), "t.yaml:1:1: l: item 3 requested from a list of 3");
  EXPECT_EQ(ErrorOf([] { Root("l: 5").Require("l").size(); }),
            "t.yaml:1:4: l: expected a list, got '5'");
}

TEST(YamlNodeTest, FixedSizeNumberLists) {
  const YamlNode root = Root("p: [1, 2, 3]\nv: [0.5, -1]\n");
  const auto p = root.Require("p").AsNumbers<3>("[x, y, theta]");
  EXPECT_EQ(p[0], 1.0);
  EXPECT_EQ(p[2], 3.0);
  EXPECT_EQ(root.Require("v").As<Eigen::Vector2d>(), Eigen::Vector2d(0.5, -1));
  EXPECT_EQ(ErrorOf([&] { root.Require("p").As<Eigen::Vector2d>(); }),
            "t.yaml:1:1: p: expected a list of 2 numbers, got a list of 3 items");
  EXPECT_EQ(ErrorOf([&] { root.Require("v").AsNumbers<1>("[s]"); }),
            "t.yaml:2:1: v: expected a list of 1 number [s], got a list of 2 items");
}

TEST(YamlNodeTest, Choices) {
  const YamlNode root = Root("m: bounce\nn: Bounce\n");
  EXPECT_EQ(root.Require("m").AsChoice({"static", "linear", "bounce"}), 2u);
  EXPECT_EQ(ErrorOf([&] {
              root.Require("n").AsChoice({"static", "bounce"});
            }),
            "t.yaml:2:4: n: expected one of: static, bounce, got 'Bounce'");
}

TEST(YamlNodeTest, FailAtUsesTheDeepestRecordedNodeOnThePath) {
  const YamlNode root = Root("w:\n  r:\n    - {a: 1}\n    - {a: 2, b: [5, 6]}\n");
  const YamlNode w = root.Require("w");
  EXPECT_EQ(ErrorOf([&] { w.FailAt("r[1].b[1]", "bad"); }), "t.yaml:4:21: w.r[1].b[1]: bad");
  // r[1].c is absent: reported at r[1].
  EXPECT_EQ(ErrorOf([&] { w.FailAt("r[1].c", "bad"); }), "t.yaml:4:7: w.r[1].c: bad");
  // Nothing below w matches: reported at w itself.
  EXPECT_EQ(ErrorOf([&] { w.FailAt("q", "bad"); }), "t.yaml:1:1: w.q: bad");
  EXPECT_EQ(ErrorOf([&] { root.FailAt("w.r[0]", "bad"); }), "t.yaml:3:7: w.r[0]: bad");
}

TEST(YamlNodeTest, RethrowAtMapsAValidatorsFieldPathToItsLine) {
  const YamlNode root = Root("robots:\n  - {mass: 1}\n  - {mass: -1}\n");
  EXPECT_EQ(ErrorOf([&] {
              root.RethrowAt(std::invalid_argument("robots[1].mass: expected > 0, got -1"));
            }),
            "t.yaml:3:12: robots[1].mass: expected > 0, got -1");
  // A message that does not start with a field path is reported at the node, whole.
  EXPECT_EQ(ErrorOf([&] { root.RethrowAt(std::invalid_argument("something odd: 3")); }),
            "t.yaml:1:1: something odd: 3");
  // An InputError passes through unchanged.
  EXPECT_EQ(ErrorOf([&] {
              root.RethrowAt(InputError({"other.yaml", 9, 9}, "k", "d"));
            }),
            "other.yaml:9:9: k: d");
}

TEST(YamlNodeTest, DocumentLevelErrors) {
  EXPECT_EQ(ParseError("a: [1, 2\nb: 3\n"),
            "t.yaml:2:2: YAML syntax error: end of sequence flow not found");
  EXPECT_EQ(ParseError("a: 1\na: 2\n"), "t.yaml:2:1: a: duplicate key (first on line 1)");
  EXPECT_EQ(ParseError("m:\n  x: 1\n  y: 2\n  x: 3\n"),
            "t.yaml:4:3: m.x: duplicate key (first on line 2)");
  EXPECT_EQ(ParseError("? [a]\n: 1\n"), "t.yaml:1:3: expected a scalar key, got a complex key");
  EXPECT_EQ(ParseError("a: 1\n---\nb: 2\n"), "t.yaml:3:1: expected one YAML document, got 2");
  EXPECT_EQ(ErrorOf([] { YamlDocument::Load("/nonexistent/t.yaml"); }),
            "/nonexistent/t.yaml: cannot read file: No such file or directory");
  EXPECT_TRUE(YamlDocument::Parse("", "t.yaml").root().IsNull());
  EXPECT_TRUE(YamlDocument::Parse("# only a comment\n", "t.yaml").root().IsNull());
}

// A token that cannot start a node, left at the top level after a document (a line starting with
// ',' below an indented mapping), made yaml-cpp 0.7's YAML::LoadAll report empty documents
// forever without consuming it, its memory growing: world_yaml_fuzz found it. It is a syntax error
// at the token.
TEST(YamlNodeTest, AStrayTokenAfterADocumentIsASyntaxErrorNotAHang) {
  EXPECT_EQ(ParseErrorWithin(",\n", 20),
            "t.yaml:1:1: YAML syntax error: expected a node or the end of the document, got ','");
  EXPECT_EQ(ParseErrorWithin("  a: 1\n, 2, 0]\n", 20),
            "t.yaml:2:1: YAML syntax error: expected a node or the end of the document, got ','");
  EXPECT_EQ(ParseErrorWithin("a: 1\n---\n,\n", 20),
            "t.yaml:3:1: YAML syntax error: expected a node or the end of the document, got ','");
  const std::string found =
      ReadTextFile(std::filesystem::path(RLNAV_SOURCE_DIR) /
                   "fuzz/regressions/world_yaml_fuzz/yaml_cpp_loadall_hang.yaml");
  EXPECT_EQ(ParseErrorWithin(found, 20),
            "t.yaml:12:1: YAML syntax error: expected a node or the end of the document, got ','");
  // Documents that are only separated are still counted, and an empty stream is no document.
  EXPECT_EQ(ParseErrorWithin("a: 1\n---\nb: 2\n---\nc: 3\n", 20),
            "t.yaml:3:1: expected one YAML document, got 3");
  EXPECT_EQ(ParseErrorWithin("---\n---\n", 20), "t.yaml:3:1: expected one YAML document, got 2");
}

// --- issue 29: memory from small inputs ---

// A "billion laughs" document: `levels` anchors a, b, c, ..., each a list of ten aliases of the one
// before (a: ten scalars), 10^levels nodes once expanded.
std::string AliasBomb(int levels) {
  std::string text = "a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (char level = 'b'; level < 'a' + levels; ++level) {
    const std::string alias = std::string("*") + static_cast<char>(level - 1);
    text += std::string(1, level) + ": &" + level + " [";
    for (int i = 0; i < 10; ++i)
      text += (i > 0 ? ", " : "") + alias;
    text += "]\n";
  }
  return text;
}

// The 419-byte bomb of the issue (7 levels) took 1.8 GB in `rlnav check`, 10 levels ran out of
// memory: the walk over the document recorded a key path for every node of the expanded tree. The
// nodes are now counted as yaml-cpp parses, an alias as the nodes its anchor has: line 5's 8th
// alias passes 100,000 (1 + 12 + 112 + 1112 + 11112 + 2 + 8 * 11111 = 101,239 nodes).
TEST(YamlNodeTest, AnAliasBombIsRefusedAtTheAliasThatPassesTheNodeLimit) {
  const std::string expected =
      "bomb.yaml:5:36: the alias *d expands the document to more than 100000 nodes, the most a "
      "YAML document may have";
  // 6 levels first (10^6 nodes, ~200 MB without the limit): the assertion ends the test before
  // the 7 and 10 levels if the limit is missing.
  ASSERT_EQ(ErrorOf([] { YamlDocument::Parse(AliasBomb(6), "bomb.yaml"); }), expected);
  EXPECT_EQ(ErrorOf([] { YamlDocument::Parse(AliasBomb(7), "bomb.yaml"); }), expected);
  EXPECT_EQ(ErrorOf([] { YamlDocument::Parse(AliasBomb(10), "bomb.yaml"); }), expected);
  // Aliases within the limit read as their anchor, at the paths they are reached by.
  const YamlNode root = Root("a: &a [1, 2]\nb: *a\nc: [*a, *a]\n");
  EXPECT_EQ(root.Require("b").As<std::vector<double>>(), (std::vector<double>{1, 2}));
  EXPECT_EQ(root.Require("c").At(1).At(0).path(), "c[1][0]");
  EXPECT_EQ(root.Require("c").At(1).At(1).As<int>(), 2);
  // An alias inside its own anchor's node would expand without end.
  EXPECT_EQ(ErrorOf([] { Root("a: &a [1, *a]\n"); }),
            "t.yaml:1:11: the alias *a is inside the node its anchor names (a recursive alias)");
}

TEST(YamlNodeTest, ANodeCountPastTheLimitIsRefusedWhileParsing) {
  // A list and 100,000 items: the last one is node 100,001, at column 2 + 2 * 99,999.
  std::string list = "[";
  for (int i = 0; i < 100000; ++i)
    list += i > 0 ? ",0" : "0";
  list += "]\n";
  EXPECT_EQ(ErrorOf([&] { Root(list); }),
            "t.yaml:1:200000: expected at most 100000 nodes in a YAML document, got more");
}

// yaml-cpp's parser recurses once per level of nesting (and gives up at 500 with "bad file"); the
// nesting is checked as the parser reports each node, so it never goes past 64, and the levels an
// alias adds are checked where the document is walked.
TEST(YamlNodeTest, NestingDeeperThanTheLimitIsRefusedBeforeTheParserRecursesIntoIt) {
  const auto nested = [](int levels) {
    return std::string(static_cast<std::size_t>(levels), '[') +
           std::string(static_cast<std::size_t>(levels), ']') + "\n";
  };
  EXPECT_EQ(Root(nested(65)).size(), 1u);  // the innermost list is 64 levels below the root
  EXPECT_EQ(ErrorOf([&] { Root(nested(66)); }),
            "t.yaml:1:66: expected nesting at most 64 levels deep");
  EXPECT_EQ(ErrorOf([&] { Root(nested(100000)); }),
            "t.yaml:1:66: expected nesting at most 64 levels deep");
  // 40 levels under a, reached 31 levels deep under b: 71 once expanded.
  const std::string text =
      "a: &a " + nested(40) + "b: " + std::string(30, '[') + "*a" + std::string(30, ']') + "\n";
  const std::string message = ErrorOf([&] { Root(text); });
  EXPECT_EQ(message.rfind("t.yaml:1:", 0), 0u) << message;
  EXPECT_NE(message.find(": b[0][0][0][0]"), std::string::npos) << message;
  EXPECT_NE(message.find("...: expected nesting at most 64 levels deep"), std::string::npos)
      << message;
}

TEST(YamlNodeTest, AKeyPathLongerThanTheLimitIsRefused) {
  // Every node's key path is kept for error locations: a long key above a long list (a 1 MB key
  // over 100,000 items) would have been 100 GB of paths.
  EXPECT_EQ(Root(std::string(256, 'k') + ": 1\n").Require(std::string(256, 'k')).As<int>(), 1);
  // The strings are built by appending: GCC 12 at -O3 warns falsely (-Warray-bounds) on
  // string(n, c) + "literal".
  std::string long_key(300, 'k');
  long_key += ": 1\n";
  std::string expected = "t.yaml:1:303: ";
  expected.append(60, 'k');
  expected += "...: expected a key path of at most 256 characters, got 300";
  EXPECT_EQ(ErrorOf([&long_key] { Root(long_key); }), expected);
}

// Issue 29: a scenario `name:` with invalid UTF-8 was written raw into metrics.md. YAML is Unicode
// text: a scalar (a key too) that is not UTF-8 is refused at its line, quoted with its bad bytes
// escaped; UTF-8, and YAML's own escapes of code points, are read as they are.
TEST(YamlNodeTest, AScalarThatIsNotUtf8IsRefusedAtItsLine) {
  EXPECT_EQ(ErrorOf([] { Root("env: leader\nname: bad\xff\xfename\n"); }),
            "t.yaml:2:7: name: expected UTF-8 text, got 'bad\\xff\\xfename' (byte 4 is not "
            "UTF-8)");
  EXPECT_EQ(ErrorOf([] { Root("description: \"cut \xc3\"\n"); }),
            "t.yaml:1:14: description: expected UTF-8 text, got 'cut \\xc3' (byte 5 is not UTF-8)");
  EXPECT_EQ(ErrorOf([] { Root("k\xe9y: 1\n"); }),
            "t.yaml:1:1: expected a key in UTF-8 text, got 'k\\xe9y' (byte 2 is not UTF-8)");
  EXPECT_EQ(ErrorOf([] { Root("robots:\n  - {name: \"r\xc0\"}\n"); }),
            "t.yaml:2:12: robots[0].name: expected UTF-8 text, got 'r\\xc0' (byte 2 is not UTF-8)");
  EXPECT_EQ(Root("name: caf\xc3\xa9\n").Require("name").As<std::string>(), "caf\xc3\xa9");
  EXPECT_EQ(Root("name: \"\\xff\"\n").Require("name").As<std::string>(), "\xc3\xbf");  // U+00FF
}

// `rlnav check /dev/zero` read until an allocation failed, and the message did not name the file.
TEST(YamlNodeTest, TextsAndFilesLargerThanTheLimitAndDevicesAreRefusedNamingThem) {
  const std::filesystem::path dir = test::CaseDirectory("rlnav_");
  // /dev/null first: read as a file it is an empty document, and the assertion ends the test
  // before /dev/zero, which would be read until the memory runs out.
  ASSERT_EQ(ErrorOf([] { YamlDocument::Load("/dev/null"); }),
            "/dev/null: cannot read file: is a character device, not a regular file");
  EXPECT_EQ(ErrorOf([] { YamlDocument::Load("/dev/zero"); }),
            "/dev/zero: cannot read file: is a character device, not a regular file");
  const std::filesystem::path fifo = dir / "pipe.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(ErrorOf([&] { YamlDocument::Load(fifo); }),
            fifo.string() + ": cannot read file: is a FIFO, not a regular file");

  // Comments, cheap to parse: only the size decides.
  std::string largest(kMaxYamlBytes, ' ');  // "#   ...   \n", kMaxYamlBytes in all
  largest.front() = '#';
  largest.back() = '\n';
  EXPECT_TRUE(YamlDocument::Parse(largest, "t.yaml").root().IsNull());
  EXPECT_EQ(ParseError(largest + "\n"),
            "t.yaml: 1048577 bytes, more than the 1 MiB a YAML document may have");
  const std::filesystem::path big = test::WriteFile(dir / "big.yaml", largest + "\n");
  EXPECT_EQ(ErrorOf([&] { YamlDocument::Load(big); }),
            big.string() + ": 1048577 bytes, more than the 1 MiB a YAML file may have");
  std::filesystem::remove_all(dir);
}

TEST(YamlNodeTest, NodesKeepTheirDocumentAlive) {
  const YamlNode x = YamlDocument::Parse("a: {b: 3}\n", "t.yaml").root().Require("a");
  // The document is gone; the node still reads and still reports locations.
  EXPECT_EQ(x.Require("b").As<int>(), 3);
  EXPECT_EQ(ErrorOf([&] { x.FailAt("b", "d"); }), "t.yaml:1:8: a.b: d");
}

}  // namespace
}  // namespace rlnav
