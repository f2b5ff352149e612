#include "lua_sandbox.hpp"

#include <live/cpp/order_text.hpp>

#include <algorithm>
#include <cmath>

namespace live::lua {
namespace {

// The host's white space and case folding, so that same_name() agrees with normalize_text().
using live::sdk::ascii_lower;
using live::sdk::is_order_space;

// Reads a text as normalize_text() writes it, one character at a time (-1 at the end).
class NormalizedReader {
 public:
  NormalizedReader(const char* text, size_t length) : at_(text), end_(text + length) {
    skip_space();
  }
  int next() {
    if (at_ == end_) return -1;
    if (is_order_space(*at_)) {
      skip_space();
      return at_ == end_ ? -1 : ' ';
    }
    return static_cast<unsigned char>(ascii_lower(*at_++));
  }

 private:
  void skip_space() {
    while (at_ != end_ && is_order_space(*at_))
      ++at_;
  }
  const char* at_;
  const char* end_;
};

bool is_placeholder_name(std::string_view name) {
  if (name.empty() || !(name[0] == '_' || (name[0] >= 'a' && name[0] <= 'z'))) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return c == '_' || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
  });
}

bool is_continuation_byte(char c) {
  return (static_cast<unsigned char>(c) & 0xC0) == 0x80;
}

}  // namespace

std::string normalize_text(std::string_view text) {
  return live::sdk::normalize_order(text);
}

bool same_name(const char* a, size_t a_length, const char* b, size_t b_length) {
  NormalizedReader left(a, a_length), right(b, b_length);
  for (;;) {
    const int x = left.next();
    const int y = right.next();
    if (x != y) return false;
    if (x == -1) return true;
  }
}

std::vector<std::string> split_words(const std::string& text) {
  std::vector<std::string> words;
  size_t begin = 0;
  while (begin < text.size()) {
    size_t end = text.find(' ', begin);
    if (end == std::string::npos) end = text.size();
    if (end > begin) words.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return words;
}

std::string parse_pattern(const std::string& pattern, std::vector<PatternToken>& tokens) {
  tokens.clear();
  for (const std::string& word : split_words(pattern)) {
    const bool opens = word.find('<') != std::string::npos;
    const bool closes = word.find('>') != std::string::npos;
    if (!opens && !closes) {
      tokens.push_back(PatternToken{false, word});
      continue;
    }
    const std::string name = word.size() >= 2 ? word.substr(1, word.size() - 2) : "";
    if (word.front() != '<' || word.back() != '>' || !is_placeholder_name(name)) {
      return "expected a placeholder such as <object> as a whole word, found '" + word + "'";
    }
    for (const PatternToken& token : tokens) {
      if (token.placeholder && token.text == name) {
        return "expected each placeholder once, found <" + name + "> twice";
      }
    }
    tokens.push_back(PatternToken{true, name});
  }
  if (tokens.empty()) return "expected a pattern of words and placeholders, found an empty text";
  return "";
}

SourcePlace place_of_offset(std::string_view source, size_t offset) {
  offset = std::min(offset, source.size());
  SourcePlace place{1, 1};
  size_t i = 0;
  while (i < offset) {
    const char c = source[i];
    if (c == '\n' || c == '\r') {
      // A pair of different break characters is one line break, as in Lua's lexer.
      if (i + 1 < source.size() && (source[i + 1] == '\n' || source[i + 1] == '\r') &&
          source[i + 1] != c) {
        ++i;
      }
      ++i;
      ++place.line;
      place.column = 1;
      continue;
    }
    if (!is_continuation_byte(c)) ++place.column;
    ++i;
  }
  // A column counts code points: the bytes that continue one do not move it.
  if (offset < source.size() && is_continuation_byte(source[offset]) && place.column > 1) {
    --place.column;
  }
  return place;
}

SourcePlace syntax_error_place(std::string_view source, std::string_view message,
                               size_t bytes_read) {
  bytes_read = std::min(bytes_read, source.size());
  const bool at_end = bytes_read == source.size();
  // The lexer holds one character past the token it stopped at (when not at the end).
  const size_t token_end = at_end ? bytes_read : bytes_read - (bytes_read > 0 ? 1 : 0);
  const size_t near = message.rfind(" near ");
  if (near == std::string_view::npos) return place_of_offset(source, token_end);
  const std::string_view what = message.substr(near + 6);
  if (what == "<eof>") {
    // Past the last character that is not white space: where the text stops making sense.
    size_t end = source.size();
    while (end > 0 && is_order_space(source[end - 1]))
      --end;
    return place_of_offset(source, end);
  }
  if (what.size() < 2 || what.front() != '\'' || what.back() != '\'') {
    return place_of_offset(source, token_end);
  }
  const std::string_view token = what.substr(1, what.size() - 2);
  if (token.empty() || token.size() > token_end) return place_of_offset(source, token_end);
  if (source.substr(token_end - token.size(), token.size()) == token) {
    return place_of_offset(source, token_end - token.size());
  }
  // A string token holds its escapes decoded, so it may not be found as written: the last place
  // it is found before the lexer stopped, else where the lexer stopped.
  const size_t found = source.substr(0, token_end).rfind(token);
  return place_of_offset(source, found != std::string_view::npos ? found : token_end);
}

double pattern_cost(size_t subject_length, std::string_view pattern, bool plain) {
  const double n = static_cast<double>(subject_length) + 1.0;
  const double m = static_cast<double>(pattern.size()) + 1.0;
  if (plain) return n * m;
  size_t i = 0;
  const bool anchored = !pattern.empty() && pattern[0] == '^';
  if (anchored) i = 1;
  int multipliers = 0;
  while (i < pattern.size()) {
    const char c = pattern[i];
    bool single = true;  // a single-character class, which a quantifier may follow
    if (c == '%' && i + 1 < pattern.size()) {
      const char e = pattern[i + 1];
      if (e == 'b') {
        i += 4;
        single = false;
      } else if (e == 'f') {
        i += 2;
        if (i < pattern.size() && pattern[i] == '[') {
          ++i;
          if (i < pattern.size() && pattern[i] == '^') ++i;
          if (i < pattern.size()) ++i;  // a ']' first is part of the set
          while (i < pattern.size() && pattern[i] != ']') {
            if (pattern[i] == '%') ++i;
            ++i;
          }
          ++i;
        }
        single = false;
      } else {
        if (e >= '1' && e <= '9') ++multipliers;  // a back-reference compares a whole capture
        i += 2;
      }
    } else if (c == '[') {
      ++i;
      if (i < pattern.size() && pattern[i] == '^') ++i;
      if (i < pattern.size()) ++i;
      while (i < pattern.size() && pattern[i] != ']') {
        if (pattern[i] == '%') ++i;
        ++i;
      }
      ++i;
    } else if (c == '(' || c == ')' || (c == '$' && i + 1 == pattern.size())) {
      ++i;
      single = false;
    } else {
      ++i;
    }
    if (single && i < pattern.size() &&
        (pattern[i] == '*' || pattern[i] == '+' || pattern[i] == '-' || pattern[i] == '?')) {
      ++multipliers;
      ++i;
    }
  }
  const int exponent = multipliers + (anchored ? 0 : 1);
  if (exponent == 0) return m;
  const double cost = std::pow(n, exponent) * (multipliers == 0 ? m : 1.0);
  return std::min(cost, 1e30);
}

}  // namespace live::lua
