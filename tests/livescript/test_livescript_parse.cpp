// Loading livescript scripts: the shipped library loads cleanly; every kind of bad script is
// refused with one error at the right line and column saying what was expected and what was
// found; a failed load changes nothing; scripts are replaced by file name.
#include <algorithm>
#include <string>

#include "livescript_test.hpp"

namespace live::livescript::test {
namespace {

TEST(LivescriptLoad, TheOrderLibraryLoadsWithItsPatternsInTheContractsOrder) {
  Library library;
  Diagnostics diagnostics;
  ASSERT_TRUE(library.load("orders.live", order_library(), diagnostics));
  EXPECT_TRUE(diagnostics.all.empty());
  // docs/orders.md, "The orders", in the order it lists them.
  const std::vector<std::string> expected = {"walk to <object>",
                                             "go to <object>",
                                             "grasp <object>",
                                             "look at <object>",
                                             "sit down",
                                             "sit on <object>",
                                             "wave"};
  EXPECT_EQ(library.patterns(), expected);
}

struct BadScript {
  std::string name;
  std::string source;
  uint32_t line;
  uint32_t column;
  std::string message;  // the whole message
};

void PrintTo(const BadScript& bad, std::ostream* out) {
  *out << bad.name;
}

class BadScripts : public ::testing::TestWithParam<BadScript> {};

TEST_P(BadScripts, AreRefusedWithOneErrorAtTheirLineAndColumn) {
  const BadScript& bad = GetParam();
  Library library;
  Diagnostics diagnostics;
  EXPECT_FALSE(library.load("t.live", bad.source, diagnostics));
  ASSERT_EQ(diagnostics.all.size(), 1u);
  const Diagnostic& error = diagnostics.all[0];
  EXPECT_EQ(error.level, LIVE_LOG_ERROR);
  EXPECT_EQ(error.file, "t.live");
  EXPECT_EQ(error.line, bad.line);
  EXPECT_EQ(error.column, bad.column);
  EXPECT_EQ(error.message, bad.message);
  EXPECT_TRUE(library.patterns().empty());
}

const std::string kWave = "order \"wave\"\n";  // line 1 of most cases

// Columns are counted by hand from the sources, from 1, in characters.
INSTANTIATE_TEST_SUITE_P(
    Livescript, BadScripts,
    ::testing::Values(
        BadScript{"EndWithoutValue", kWave + "  task wave: playback bones right_arm end\nend\n", 2,
                  42,
                  "expected a value (a number, a text in quotes, a name, '(' or '['), found the "
                  "end of the line"},
        BadScript{"TextNotClosed", "order \"wave\n", 1, 12,
                  "expected '\"' to close the text begun at 1:7, found the end of the line"},
        BadScript{"NameOfAnotherCase", "const REACH = 0.55\n" + kWave + "  let a = REACh\nend\n", 3,
                  11,
                  "expected a name defined above (by const or let), found \"REACh\" (names are "
                  "case-sensitive: REACH?)"},
        BadScript{"OrderNotClosed", kWave + "  stop\n", 3, 1,
                  "expected 'end' to close the order begun at 1:1, found the end of the file"},
        BadScript{"TextMinusNumber", kWave + "  let a = \"a\" - 1\nend\n", 2, 15,
                  "expected two numbers around '-', found a text and a number"},
        BadScript{"UnknownField", "order \"walk to <object>\"\n  let p = object.positon\nend\n", 2,
                  18,
                  "expected an object's field (name, position, size, shape), found the name "
                  "\"positon\""},
        BadScript{"ObjectWithoutPlaceholder", kWave + "  let p = object.name\nend\n", 2, 11,
                  "expected object(\"name\"): the pattern \"wave\" has no <object> (nor 'with "
                  "object') for 'object' to be"},
        BadScript{"UnknownPlaceholder", "order \"walk to <thing>\"\nend\n", 1, 7,
                  "expected <object> as a word of its own in the pattern, found \"<thing>\""},
        BadScript{"TwoPlaceholders", "order \"put <object> on <object>\"\nend\n", 1, 7,
                  "expected one <object> at most in the pattern \"put <object> on <object>\", "
                  "found two"},
        BadScript{"LetTwice", kWave + "  let a = 1\n  let a = 2\nend\n", 3, 7,
                  "expected a new name, found \"a\", which the let at 2:7 defines"},
        BadScript{"LetOfItself", kWave + "  let a = a + 1\nend\n", 2, 11,
                  "expected a name defined above (by const or let), found \"a\""},
        BadScript{"LetOfAReservedWord", kWave + "  let end = 1\nend\n", 2, 7,
                  "expected a new name after 'let', found the reserved word \"end\""},
        BadScript{"ConditionNotABoolean", kWave + "  if 1 + 2\n  end\nend\n", 2, 6,
                  "expected a condition (true or false, like a comparison) after 'if', found a "
                  "number"},
        BadScript{"UnknownPriority", kWave + "  task w: playback bones head priority urgent\nend\n",
                  2, 40,
                  "expected base, low, medium or high after 'priority', found the name \"urgent\""},
        BadScript{"UnknownTaskField", kWave + "  task w: playback bones head duration 3\nend\n", 2,
                  31,
                  "expected a task field (bones, start, end, after, priority, weight, fade_in, "
                  "fade_out, character), 'with' and the MCM's parameters, or the end of the line, "
                  "found the name \"duration\""},
        BadScript{"FieldTwice", kWave + "  task w: playback start 1 start 2\nend\n", 2, 28,
                  "expected each task field once, found \"start\" again (first at 2:20)"},
        BadScript{"ParameterTwice", kWave + "  task w: playback with clip \"a\", clip \"b\"\nend\n",
                  2, 35, "expected each parameter once, found \"clip\" again (first at 2:25)"},
        BadScript{"TaskWithoutColon", kWave + "  task walk playback\nend\n", 2, 13,
                  "expected ':' after the task's name (task walk: playback ...), found the name "
                  "\"playback\""},
        BadScript{"UnknownFunction", kWave + "  let a = cosh(1)\nend\n", 2, 11,
                  "expected a function (sqrt, atan2, min, max, abs, sin, cos, object, clip), "
                  "found \"cosh\""},
        BadScript{"TooFewArguments", kWave + "  let a = atan2(1)\nend\n", 2, 11,
                  "expected 2 values for atan2(), found 1"},
        BadScript{"ArgumentOfTheWrongType", kWave + "  let a = sqrt(\"4\")\nend\n", 2, 16,
                  "expected a number for sqrt(), found a text"},
        BadScript{"ConstantReadingAClip", "const A = clip(\"walk\").duration\n", 1, 11,
                  "expected a value known when the script loads, found \"clip\"(), which reads "
                  "the scene: a constant cannot"},
        BadScript{"ConstantReadingTheCharacter", "const A = character.heading\n", 1, 11,
                  "expected a value known when the script loads, found \"character\", which "
                  "reads the scene: a constant cannot"},
        BadScript{"ConstantDividedByZero", "const A = 1 / 0\n", 1, 13,
                  "expected a divisor other than 0 after '/', found 0 (division by zero)"},
        BadScript{"UnknownEscape", "order \"wa\\ve\"\nend\n", 1, 10,
                  "expected \\\", \\\\, \\n or \\t, found '\\' followed by 'v'"},
        BadScript{"UnexpectedCharacter", kWave + "  let a = 1 @ 2\nend\n", 2, 13,
                  "expected a name, a number, a text in quotes or an operator, found '@'"},
        BadScript{"ColumnsCountCharactersNotBytes", kWave + "  info \"\xc3\xa9\" @\nend\n", 2, 12,
                  "expected a name, a number, a text in quotes or an operator, found '@'"},
        BadScript{"NameOutsideAscii", kWave + "  let \xc3\xbc = 1\nend\n", 2, 7,
                  "expected a name, a number, a text in quotes or an operator, found "
                  "'\xc3\xbc'"},
        BadScript{"ControlByte", kWave + "  let a = \x01\nend\n", 2, 11,
                  "expected a name, a number, a text in quotes or an operator, found the byte "
                  "0x01"},
        BadScript{"NumberGluedToAName", kWave + "  let a = 3abc\nend\n", 2, 12,
                  "expected a space or an operator after the number 3, found 'a'"},
        BadScript{"NumberTooLarge", kWave + "  let a = 1e999\nend\n", 2, 11,
                  "expected a number of at most about 1.8e308, found 1e999"},
        BadScript{"ChainedComparison", kWave + "  if 1 < 2 < 3\n  end\nend\n", 2, 12,
                  "expected one comparison at a time (join them with 'and'), found '<'"},
        BadScript{"ParenthesisNotClosed", kWave + "  let a = (1 + 2\n  let b = 3\nend\n", 3, 3,
                  "expected ')' to close the '(' at 2:11, found the word \"let\""},
        BadScript{"MixedList", kWave + "  let a = [1, \"x\"]\nend\n", 2, 15,
                  "expected a number like the list's first element, found a text"},
        BadScript{"EmptyList", kWave + "  let a = []\nend\n", 2, 12,
                  "expected a value in the list (a list is never empty), found ']'"},
        BadScript{"NoZOfTwoNumbers", kWave + "  let a = [1, 2].z\nend\n", 2, 18,
                  "expected a list of at least 3 numbers before .z, found one of 2"},
        BadScript{"ParameterGivenAnObject",
                  "order \"grasp <object>\"\n  task g: ik bones right_arm with goal_object "
                  "object\nend\n",
                  2, 47,
                  "expected a number, a text, true or false, or a list as the value of "
                  "\"goal_object\", found an object (its name is .name)"},
        BadScript{"WeightKeysNotInPairs",
                  kWave + "  task w: playback bones head end 1 weight keys [0, 1, 1]\nend\n", 2, 49,
                  "expected a list of (u, weight) pairs, [u, w, u, w, ...], after 'keys', found "
                  "a list of 3 numbers"},
        BadScript{"PatternTwice", kWave + "end\norder \"Wave\"\nend\n", 3, 7,
                  "expected a new pattern, found \"wave\", which the order at 1:1 declares"},
        BadScript{"ObjectBoundTwice", "order \"walk to <object>\" with object \"chair\"\nend\n", 1,
                  38,
                  "expected no 'with object' after the pattern \"walk to <object>\", which has "
                  "its <object>"},
        BadScript{"ElseWithoutIf", kWave + "  else\nend\n", 2, 3,
                  "expected 'end' to close the order begun at 1:1, found the word \"else\""},
        BadScript{"UnknownStatement", kWave + "  walk\nend\n", 2, 3,
                  "expected a statement (let, if, task, kill, stop, info, warn or error) or "
                  "'end', found the name \"walk\""},
        BadScript{"StatementOutsideAnOrder", "let a = 1\n", 1, 1,
                  "expected 'order' or 'const' at the start of a line, found the word \"let\""},
        BadScript{"EndFollowedByMore", kWave + "end wave\n", 2, 5,
                  "expected the end of the line after 'end', found the name \"wave\""},
        BadScript{"MessageOfAList", kWave + "  warn [1, 2]\nend\n", 2, 8,
                  "expected a text (or a number) to say after 'warn', found a list of numbers"},
        BadScript{"CrLfLinesCountOnce", "order \"wave\"\r\n  let a = 1\r\n  let b = @\r\nend\r\n",
                  3, 11, "expected a name, a number, a text in quotes or an operator, found '@'"},
        BadScript{"DeepUnaryMinus", kWave + "  let a = " + std::string(250, '-') + "1\nend\n", 2,
                  210, "expected an expression nested 200 levels deep at most, found more"},
        BadScript{"LongSum",
                  kWave + "  let a = 1" +
                      [] {
                        std::string terms;
                        for (int i = 0; i < 250; ++i)
                          terms += "+1";
                        return terms;
                      }() +
                      "\nend\n",
                  2, 410, "expected an expression nested 200 levels deep at most, found more"},
        BadScript{
            "DeepParentheses",
            kWave + "  let a = " + std::string(250, '(') + "1" + std::string(250, ')') + "\nend\n",
            2, 211, "expected an expression nested 200 levels deep at most, found more"},
        BadScript{"IfsNestedTooDeep",
                  kWave +
                      [] {
                        std::string ifs;
                        for (int i = 0; i < 33; ++i)
                          ifs += "if true\n";
                        return ifs;
                      }(),
                  34, 1,
                  "expected ifs nested 32 deep at most (an else if counts as one more), found "
                  "more"}),
    [](const auto& info) { return info.param.name; });

// Where the cases above put their errors, worked out: "  task wave: playback bones right_arm
// end" is 41 characters, so its end of line is column 42. The expression is the first level, so
// the k-th '-' (column 10 + k) is level k + 1 and the 200th trips the guard, column 210; inside
// the k-th '(' the expression one level deeper begins at column 11 + k, 211 for k = 200. The k-th
// '+' of "1+1+..." from column 11 is at 10 + 2k and the sum there is k + 1 deep: column 410. The
// 33rd `if` is on line 34.

TEST(LivescriptLoad, AScriptTooLargeIsRefusedBeforeItIsRead) {
  Library library;
  Diagnostics diagnostics;
  const std::string source(kMaxScriptBytes + 1, '#');
  EXPECT_FALSE(library.load("big.live", source, diagnostics));
  ASSERT_EQ(diagnostics.all.size(), 1u);
  EXPECT_EQ(diagnostics.all[0].line, 0u);
  EXPECT_EQ(diagnostics.all[0].text(),
            "big.live: expected a script of 262144 bytes at most, found 262145");
}

TEST(LivescriptLoad, AFailedLoadKeepsWhatWasLoaded) {
  Library library;
  Diagnostics diagnostics;
  ASSERT_TRUE(library.load("orders.live", order_library(), diagnostics));
  const std::vector<std::string> before = library.patterns();
  EXPECT_FALSE(library.load("orders.live", "order \"wave\"\n", diagnostics));
  EXPECT_EQ(library.patterns(), before);
}

TEST(LivescriptLoad, AScriptOfTheSameFileNameReplacesTheEarlierOneInItsPlace) {
  Library library;
  Diagnostics diagnostics;
  ASSERT_TRUE(library.load("a.live", "order \"wave\"\nend\norder \"nod\"\nend\n", diagnostics));
  ASSERT_TRUE(library.load("b.live", "order \"bow\"\nend\n", diagnostics));
  ASSERT_TRUE(library.load("a.live", "order \"shrug\"\nend\n", diagnostics));
  EXPECT_EQ(library.patterns(), (std::vector<std::string>{"shrug", "bow"}));
  EXPECT_TRUE(diagnostics.all.empty());
}

TEST(LivescriptLoad, APatternAnEarlierScriptHasIsLoadedWithAWarningThatTheEarlierWins) {
  Library library;
  Diagnostics diagnostics;
  ASSERT_TRUE(library.load("orders.live", order_library(), diagnostics));
  ASSERT_TRUE(library.load("mine.live", "\norder \"wave\"\nend\n", diagnostics));
  ASSERT_EQ(diagnostics.all.size(), 1u);
  EXPECT_EQ(diagnostics.all[0].level, LIVE_LOG_WARNING);
  // The line of the shipped library's `order "wave"`.
  const std::string library_text = order_library();
  const size_t at = library_text.find("\norder \"wave\"");
  ASSERT_NE(at, std::string::npos);
  const auto line = std::count(library_text.begin(), library_text.begin() + at + 1, '\n') + 1;
  EXPECT_EQ(diagnostics.all[0].text(),
            "mine.live:2:7: the pattern \"wave\" is declared by "
            "orders.live:" +
                std::to_string(line) + " too; that one is tried first");
  EXPECT_EQ(library.patterns().back(), "wave");
  EXPECT_EQ(library.patterns().size(), 8u);
}

TEST(LivescriptLoad, PatternsAreNormalisedLikeOrders) {
  Library library;
  Diagnostics diagnostics;
  ASSERT_TRUE(library.load("a.live", "order \"  Walk   TO <Object>. \"\nend\n", diagnostics));
  EXPECT_EQ(library.patterns(), std::vector<std::string>{"walk to <object>"});
}

TEST(LivescriptLoad, AnEmptyScriptAndOneOfCommentsHaveNoOrders) {
  Library library;
  Diagnostics diagnostics;
  EXPECT_TRUE(library.load("empty.live", "", diagnostics));
  EXPECT_TRUE(library.load("comments.live", "# nothing\n\n   # here either\n", diagnostics));
  EXPECT_TRUE(library.patterns().empty());
  EXPECT_TRUE(diagnostics.all.empty());
}

TEST(LivescriptLoad, AtMost64ScriptsAreLoaded) {
  Library library;
  Diagnostics diagnostics;
  for (size_t i = 0; i < kMaxScripts; ++i) {
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "lit" + std::to_string().
    std::string name = "s";
    name += std::to_string(i);
    name += ".live";
    ASSERT_TRUE(library.load(name, "", diagnostics));
  }
  EXPECT_FALSE(library.load("one-more.live", "", diagnostics));
  ASSERT_EQ(diagnostics.all.size(), 1u);
  EXPECT_EQ(diagnostics.all[0].text(),
            "one-more.live: expected 64 scripts at most in a unit, found one more");
  // Replacing one of them is still fine.
  EXPECT_TRUE(library.load("s3.live", "order \"wave\"\nend\n", diagnostics));
}

}  // namespace
}  // namespace live::livescript::test

namespace live::livescript::test {
namespace {

// Every one-character edit of the shipped library (the character deleted, or replaced by one
// that often breaks a parse) either loads, or is refused with one error placed inside the
// script; what loads runs every order on the scene without more than one error each.
TEST(LivescriptLoad, EveryOneCharacterEditOfTheLibraryLoadsOrIsRefusedWithOnePlacedError) {
  const std::string library = order_library();
  const auto lines = static_cast<uint32_t>(std::count(library.begin(), library.end(), '\n') + 1);
  const std::string replacements = std::string("\"()[]#,\n-x0") + '\0' + "\xc3";
  size_t loaded = 0, refused = 0;
  for (size_t at = 0; at < library.size(); ++at) {
    for (size_t r = 0; r <= replacements.size(); ++r) {
      std::string edited = library;
      if (r == replacements.size()) {
        edited.erase(at, 1);
      } else {
        edited[at] = replacements[r];
      }
      Library unit;
      Diagnostics diagnostics;
      if (unit.load("edited.live", edited, diagnostics)) {
        ++loaded;
        for (const std::string& pattern : unit.patterns()) {
          SceneData scene = round_scene();
          std::string order = pattern;
          if (const size_t hole = order.find("<object>"); hole != std::string::npos) {
            order.replace(hole, 8, "the red box");
          }
          unit.handle(order, scene);
          size_t errors = 0;
          for (const Diagnostic& d : scene.diagnostics)
            errors += d.level == LIVE_LOG_ERROR;
          ASSERT_LE(errors, 1u) << "edit at " << at << " with " << r << ", order " << order;
        }
        continue;
      }
      ++refused;
      ASSERT_EQ(diagnostics.all.size(), 1u) << "edit at " << at << " with " << r;
      const Diagnostic& error = diagnostics.all[0];
      EXPECT_GE(error.line, 1u) << "edit at " << at << " with " << r;
      EXPECT_LE(error.line, lines + 1) << "edit at " << at << " with " << r;
      EXPECT_GE(error.column, 1u) << "edit at " << at << " with " << r;
      EXPECT_EQ(error.message.rfind("expected ", 0), 0u) << error.message;
    }
  }
  // Most edits of a comment or a text still load; most of the rest do not.
  EXPECT_GT(loaded, 0u);
  EXPECT_GT(refused, loaded / 4);
}

}  // namespace
}  // namespace live::livescript::test
