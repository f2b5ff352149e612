// The pieces of the Lua unit that need no Lua state: order text, patterns and the place of a
// syntax error. Kept apart so that the tests can check them one by one.
#ifndef LIVE_LUA_SANDBOX_HPP
#define LIVE_LUA_SANDBOX_HPP

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace live::lua {

// The order text as the host gives it to scripts (docs/orders.md): trimmed, lower case, runs of
// white space made one space, a final '.' or '!' dropped.
std::string normalize_text(std::string_view text);

// Whether two names are the same once normalised, without allocating (a script's lua_CFunction
// may not hold C++ objects across a Lua error, so it compares in place).
bool same_name(const char* a, size_t a_length, const char* b, size_t b_length);

// One word of a pattern: a literal word, or a placeholder "<object>" (text is then "object").
struct PatternToken {
  bool placeholder = false;
  std::string text;
};

// Splits a normalised pattern into tokens. Returns an empty string, or what is wrong ("expected a
// placeholder such as <object> as a whole word, found 'to<object>'").
std::string parse_pattern(const std::string& pattern, std::vector<PatternToken>& tokens);

// The words of a normalised order.
std::vector<std::string> split_words(const std::string& text);

// Where a syntax error is, from what Lua says ("unexpected symbol near 'x'") and how many bytes
// its lexer had read when it stopped (the reader feeds one byte at a time): the line and column
// (from 1, in code points) of the token Lua names.
struct SourcePlace {
  uint32_t line = 0;
  uint32_t column = 0;
};
SourcePlace syntax_error_place(std::string_view source, std::string_view message,
                               size_t bytes_read);

// The line and column (from 1, columns in code points) of a byte offset, counting line breaks as
// Lua's lexer does ("\n", "\r", "\r\n" and "\n\r" are one each).
SourcePlace place_of_offset(std::string_view source, size_t offset);

// An upper bound on the steps Lua's pattern matcher may take for one call of string.find,
// match, gmatch or gsub on a subject of `subject_length` bytes: the matcher backtracks, so each
// quantifier (*, +, -, ?) and back-reference may multiply the work by the subject's length, and
// an unanchored pattern is tried at every position. Saturates at 1e30.
double pattern_cost(size_t subject_length, std::string_view pattern, bool plain);

}  // namespace live::lua

#endif  // LIVE_LUA_SANDBOX_HPP
