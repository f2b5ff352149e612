// livescript's lexer and parser: source text to a checked, typed tree (livescript_ast.hpp).
// The first error stops the parse, with its line and column and what was expected and found.
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "livescript_ast.hpp"

namespace live::livescript {
namespace {

enum class TokenKind : uint8_t { word, number, text, symbol, newline, end_of_file };

struct Token {
  TokenKind kind = TokenKind::end_of_file;
  std::string text;  // word, text (unescaped), symbol
  double number = 0;
  Place place;
};

bool is_word_start(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool is_word_char(char c) {
  return is_word_start(c) || (c >= '0' && c <= '9');
}
bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

// A character as a message shows it: 'a', or its UTF-8 sequence, or its byte.
std::string describe_character(std::string_view rest) {
  const unsigned char c = static_cast<unsigned char>(rest[0]);
  if (c >= 0x20 && c < 0x7f) return std::string("'") + rest[0] + "'";
  size_t length = c >= 0xf0 && c < 0xf8 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 && c < 0xe0 ? 2 : 0;
  if (length > 1 && length <= rest.size() && c < 0xf8) {
    bool valid = true;
    for (size_t i = 1; i < length; ++i)
      valid = valid && (rest[i] & 0xc0) == 0x80;
    if (valid) return "'" + std::string(rest.substr(0, length)) + "'";
  }
  char text[16];
  std::snprintf(text, sizeof text, "the byte 0x%02X", c);
  return text;
}

// Turns the source into tokens, one at a time. A line ending in ',' or 'with', a line followed by
// one that begins with 'with', and a line inside open parentheses or brackets go on to the next
// line: no newline token is given there.
class Lexer {
 public:
  explicit Lexer(std::string_view source) : source_(source) {}

  Token next() {
    for (;;) {
      while (pos_ < source_.size() &&
             (source_[pos_] == ' ' || source_[pos_] == '\t' || source_[pos_] == '\r')) {
        advance();
      }
      if (pos_ < source_.size() && source_[pos_] == '#') {
        while (pos_ < source_.size() && source_[pos_] != '\n')
          advance();
      }
      if (pos_ >= source_.size()) return make(TokenKind::end_of_file, place());
      if (source_[pos_] != '\n') break;
      const Place at = place();
      advance();
      if (open_ == 0 && !continues_ && !next_line_starts_with_with()) {
        return make(TokenKind::newline, at);
      }
    }
    continues_ = false;
    const Place at = place();
    const char c = source_[pos_];
    if (is_word_start(c)) {
      const size_t begin = pos_;
      while (pos_ < source_.size() && is_word_char(source_[pos_]))
        advance();
      Token token = make(TokenKind::word, at);
      token.text = std::string(source_.substr(begin, pos_ - begin));
      continues_ = token.text == "with";
      return token;
    }
    if (is_digit(c)) return number(at);
    if (c == '"') return text(at);
    static constexpr std::array<const char*, 4> kTwo = {"<=", ">=", "==", "!="};
    for (const char* two : kTwo) {
      if (source_.substr(pos_, 2) == two) {
        advance();
        advance();
        return symbol(at, two);
      }
    }
    if (std::strchr("()[],.:=+-*/<>", c) != nullptr && c != '\0') {
      advance();
      if (c == '(' || c == '[') ++open_;
      if ((c == ')' || c == ']') && open_ > 0) --open_;
      continues_ = c == ',';
      return symbol(at, std::string(1, c));
    }
    throw ScriptError{at, "expected a name, a number, a text in quotes or an operator, found " +
                              describe_character(source_.substr(pos_))};
  }

 private:
  Place place() const { return Place{line_, column_}; }

  void advance() {
    if (source_[pos_] == '\n') {
      ++line_;
      column_ = 1;
    } else if ((static_cast<unsigned char>(source_[pos_]) & 0xc0) != 0x80) {
      // Columns count characters, not the continuation bytes of UTF-8.
      ++column_;
    }
    ++pos_;
  }

  static Token make(TokenKind kind, Place at) {
    Token token;
    token.kind = kind;
    token.place = at;
    return token;
  }
  static Token symbol(Place at, std::string text) {
    Token token = make(TokenKind::symbol, at);
    token.text = std::move(text);
    return token;
  }

  Token number(Place at) {
    const size_t begin = pos_;
    while (pos_ < source_.size() && is_digit(source_[pos_]))
      advance();
    if (pos_ < source_.size() && source_[pos_] == '.') {
      advance();
      if (pos_ >= source_.size() || !is_digit(source_[pos_])) {
        throw ScriptError{place(), "expected a digit after the decimal point, found " + found()};
      }
      while (pos_ < source_.size() && is_digit(source_[pos_]))
        advance();
    }
    if (pos_ < source_.size() && (source_[pos_] == 'e' || source_[pos_] == 'E')) {
      advance();
      if (pos_ < source_.size() && (source_[pos_] == '+' || source_[pos_] == '-')) advance();
      if (pos_ >= source_.size() || !is_digit(source_[pos_])) {
        throw ScriptError{place(), "expected the digits of an exponent, found " + found()};
      }
      while (pos_ < source_.size() && is_digit(source_[pos_]))
        advance();
    }
    if (pos_ < source_.size() && (is_word_char(source_[pos_]) || source_[pos_] == '.')) {
      throw ScriptError{place(), "expected a space or an operator after the number " +
                                     std::string(source_.substr(begin, pos_ - begin)) + ", found " +
                                     found()};
    }
    Token token = make(TokenKind::number, at);
    token.text = std::string(source_.substr(begin, pos_ - begin));
    const auto [end, error] =
        std::from_chars(token.text.data(), token.text.data() + token.text.size(), token.number);
    if (error != std::errc() || !std::isfinite(token.number)) {
      throw ScriptError{at, "expected a number of at most about 1.8e308, found " + token.text};
    }
    static_cast<void>(end);
    return token;
  }

  Token text(Place at) {
    advance();  // the opening quote
    Token token = make(TokenKind::text, at);
    for (;;) {
      if (pos_ >= source_.size() || source_[pos_] == '\n') {
        throw ScriptError{place(), "expected '\"' to close the text begun at " +
                                       std::to_string(at.line) + ":" + std::to_string(at.column) +
                                       ", found the end of the " +
                                       (pos_ >= source_.size() ? "file" : "line")};
      }
      const char c = source_[pos_];
      if (c == '"') {
        advance();
        return token;
      }
      if (c == '\\') {
        const Place escape = place();
        advance();
        const char e = pos_ < source_.size() ? source_[pos_] : '\0';
        if (e == '"' || e == '\\') {
          token.text += e;
        } else if (e == 'n') {
          token.text += '\n';
        } else if (e == 't') {
          token.text += '\t';
        } else {
          throw ScriptError{escape, "expected \\\", \\\\, \\n or \\t, found '\\' followed by " +
                                        (pos_ < source_.size() ? found() : "the end of the file")};
        }
        advance();
        continue;
      }
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t') {
        throw ScriptError{place(), "expected a printable character in the text, found " +
                                       describe_character(source_.substr(pos_))};
      }
      token.text += c;
      advance();
    }
  }

  // Whether the next line that is not blank nor a comment begins with the word `with`, which
  // continues the statement above. Blank lines are scanned once: the answer is kept for them.
  bool next_line_starts_with_with() {
    if (pos_ <= scanned_until_) return scanned_answer_;
    size_t at = pos_;
    for (;;) {
      while (at < source_.size() && (source_[at] == ' ' || source_[at] == '\t' ||
                                     source_[at] == '\r' || source_[at] == '\n')) {
        ++at;
      }
      if (at < source_.size() && source_[at] == '#') {
        while (at < source_.size() && source_[at] != '\n')
          ++at;
        continue;
      }
      break;
    }
    scanned_until_ = at;
    scanned_answer_ = source_.substr(at, 4) == "with" &&
                      (at + 4 >= source_.size() || !is_word_char(source_[at + 4]));
    return scanned_answer_;
  }

  std::string found() const {
    if (pos_ >= source_.size()) return "the end of the file";
    if (source_[pos_] == '\n') return "the end of the line";
    return describe_character(source_.substr(pos_));
  }

  std::string_view source_;
  size_t pos_ = 0;
  uint32_t line_ = 1;
  uint32_t column_ = 1;
  uint32_t open_ = 0;         // parentheses and brackets not yet closed
  bool continues_ = false;    // the last token was ',' or 'with'
  size_t scanned_until_ = 0;  // next_line_starts_with_with() looked up to here
  bool scanned_answer_ = false;
};

std::string where(Place place) {
  return std::to_string(place.line) + ":" + std::to_string(place.column);
}
std::string quoted(const std::string& text) {
  return "\"" + text + "\"";
}

constexpr std::array<const char*, 19> kKeywords = {
    "order", "end",  "let",  "const", "if",   "else",  "stop", "task", "kill", "at",
    "with",  "info", "warn", "error", "true", "false", "and",  "or",   "not"};
constexpr std::array<const char*, 9> kFields = {
    "bones", "start", "end", "after", "priority", "weight", "fade_in", "fade_out", "character"};
constexpr std::array<const char*, 9> kFunctions = {"sqrt", "atan2", "min",    "max", "abs",
                                                   "sin",  "cos",   "object", "clip"};
constexpr std::array<const char*, 4> kShapes = {"constant", "rise", "ease_in", "bell"};

template <size_t N>
bool among(const std::array<const char*, N>& words, const std::string& word) {
  return std::any_of(words.begin(), words.end(),
                     [&](const char* w) { return w != nullptr && word == w; });
}

bool is_reserved(const std::string& word) {
  return among(kKeywords, word) || among(kFields, word) || among(kFunctions, word) ||
         word == "open";
}

struct Local {
  std::string name;
  uint32_t slot = 0;
  Type type = Type::number;
  uint32_t length = 0;
  Place place;
};

struct Constant {
  std::string name;
  Value value;
  uint32_t length = 0;
  Place place;
};

class Parser {
 public:
  Parser(const std::string& file, std::string_view source) : file_(file), lexer_(source) {
    advance();
  }

  std::unique_ptr<Script> parse() {
    auto script = std::make_unique<Script>();
    script->file = file_;
    for (;;) {
      skip_newlines();
      if (current_.kind == TokenKind::end_of_file) break;
      if (is_word("const")) {
        parse_constant();
      } else if (is_word("order")) {
        script->orders.push_back(parse_order(*script));
      } else {
        expected("'order' or 'const' at the start of a line");
      }
    }
    return script;
  }

 private:
  // ---- tokens

  void advance() { current_ = lexer_.next(); }
  bool is_word() const { return current_.kind == TokenKind::word; }
  bool is_word(const char* word) const { return is_word() && current_.text == word; }
  bool is_symbol(const char* symbol) const {
    return current_.kind == TokenKind::symbol && current_.text == symbol;
  }
  bool at_end_of_line() const {
    return current_.kind == TokenKind::newline || current_.kind == TokenKind::end_of_file;
  }
  bool at_field() const { return is_word() && among(kFields, current_.text); }

  void skip_newlines() {
    while (current_.kind == TokenKind::newline)
      advance();
  }

  static std::string describe(const Token& token) {
    switch (token.kind) {
      case TokenKind::word:
        return (is_reserved(token.text) ? "the word " : "the name ") + quoted(token.text);
      case TokenKind::number:
        return "the number " + token.text;
      case TokenKind::text:
        return "the text " + quoted(token.text);
      case TokenKind::symbol:
        return "'" + token.text + "'";
      case TokenKind::newline:
        return "the end of the line";
      case TokenKind::end_of_file:
        return "the end of the file";
    }
    return "?";
  }

  [[noreturn]] static void fail(Place place, std::string message) {
    throw ScriptError{place, std::move(message)};
  }
  [[noreturn]] void expected(const std::string& what) const {
    fail(current_.place, "expected " + what + ", found " + describe(current_));
  }

  void expect_symbol(const char* symbol, const std::string& what) {
    if (!is_symbol(symbol)) expected(what);
    advance();
  }

  void expect_end_of_line(const std::string& after) {
    if (!at_end_of_line()) expected("the end of the line after " + after);
    if (current_.kind == TokenKind::newline) advance();
  }

  // A task's or an MCM's name: a word or a text.
  std::string expect_name(const std::string& what) {
    if (current_.kind != TokenKind::word && current_.kind != TokenKind::text) expected(what);
    std::string name = current_.text;
    advance();
    return name;
  }

  // ---- names

  const Local* find_local(const std::string& name) const {
    for (auto scope = scopes_.rbegin(); scope != scopes_.rend(); ++scope) {
      for (const Local& local : *scope) {
        if (local.name == name) return &local;
      }
    }
    return nullptr;
  }
  const Constant* find_constant(const std::string& name) const {
    for (const Constant& constant : constants_) {
      if (constant.name == name) return &constant;
    }
    return nullptr;
  }

  // A name a let or a const introduces.
  std::string expect_new_name(const char* after) {
    if (!is_word()) expected(std::string("a new name after '") + after + "'");
    const std::string name = current_.text;
    if (is_reserved(name)) {
      fail(current_.place, std::string("expected a new name after '") + after +
                               "', found the reserved word " + quoted(name));
    }
    if (const Local* local = find_local(name)) {
      fail(current_.place, "expected a new name, found " + quoted(name) + ", which the let at " +
                               where(local->place) + " defines");
    }
    if (const Constant* constant = find_constant(name)) {
      fail(current_.place, "expected a new name, found " + quoted(name) + ", which the const at " +
                               where(constant->place) + " defines");
    }
    advance();
    return name;
  }

  // ---- top level

  void parse_constant() {
    advance();
    const Place place = current_.place;
    const std::string name = expect_new_name("const");
    expect_symbol("=", "'=' after the constant's name");
    std::unique_ptr<Expr> value = parse_expression();
    constants_.push_back(Constant{name, evaluate_constant(*value), value->length, place});
    expect_end_of_line("the constant's value");
  }

  Pattern make_pattern(const Token& token) {
    Pattern pattern;
    pattern.place = token.place;
    pattern.text = normalize_order(token.text);
    if (pattern.text.empty()) {
      fail(token.place,
           "expected the words of an order in the pattern, found " + quoted(token.text));
    }
    std::vector<std::string> words;
    for (size_t begin = 0; begin <= pattern.text.size();) {
      size_t end = pattern.text.find(' ', begin);
      if (end == std::string::npos) end = pattern.text.size();
      words.push_back(pattern.text.substr(begin, end - begin));
      begin = end + 1;
    }
    size_t placeholder = words.size();
    for (size_t i = 0; i < words.size(); ++i) {
      const std::string& word = words[i];
      if (word.find('<') == std::string::npos && word.find('>') == std::string::npos) continue;
      if (word != "<object>") {
        fail(token.place,
             "expected <object> as a word of its own in the pattern, found " + quoted(word));
      }
      if (placeholder != words.size()) {
        fail(token.place, "expected one <object> at most in the pattern " + quoted(pattern.text) +
                              ", found two");
      }
      placeholder = i;
    }
    if (placeholder != words.size()) {
      pattern.has_object = true;
      for (size_t i = 0; i < placeholder; ++i)
        pattern.prefix += words[i] + " ";
      for (size_t i = placeholder + 1; i < words.size(); ++i)
        pattern.suffix += " " + words[i];
    }
    return pattern;
  }

  Order parse_order(const Script& script) {
    Order order;
    order.place = current_.place;
    advance();
    for (;;) {
      if (current_.kind != TokenKind::text) {
        expected("a pattern in quotes, like \"walk to <object>\"");
      }
      Pattern pattern = make_pattern(current_);
      for (const Order& other : script.orders) {
        for (const Pattern& p : other.patterns) {
          if (p.text == pattern.text) {
            fail(pattern.place, "expected a new pattern, found " + quoted(pattern.text) +
                                    ", which the order at " + where(other.place) + " declares");
          }
        }
      }
      for (const Pattern& p : order.patterns) {
        if (p.text == pattern.text) {
          fail(pattern.place, "expected a new pattern, found " + quoted(pattern.text) + " again");
        }
      }
      advance();
      if (is_word("with")) {
        advance();
        if (!is_word("object")) expected("'object' after 'with' (with object \"name\")");
        advance();
        if (current_.kind != TokenKind::text) {
          expected("the name of a scene object in quotes after 'with object'");
        }
        if (pattern.has_object) {
          fail(current_.place, "expected no 'with object' after the pattern " +
                                   quoted(pattern.text) + ", which has its <object>");
        }
        pattern.binds_object = true;
        pattern.bound_object = current_.text;
        pattern.bound_place = current_.place;
        advance();
      }
      order.patterns.push_back(std::move(pattern));
      if (!is_symbol(",")) break;
      advance();
    }
    expect_end_of_line("the order's patterns");

    in_order_ = true;
    object_missing_.reset();
    for (const Pattern& pattern : order.patterns) {
      if (!pattern.has_object && !pattern.binds_object) {
        object_missing_ = pattern.text;
        break;
      }
    }
    scopes_.assign(1, {});
    next_slot_ = 1;  // slot 0 is `object`
    order.body = parse_block();
    close_block("order", order.place);
    order.slot_count = next_slot_;
    in_order_ = false;
    return order;
  }

  // The statements up to the `end` or `else` that closes their block (not consumed).
  std::vector<Statement> parse_block() {
    std::vector<Statement> body;
    for (;;) {
      skip_newlines();
      if (current_.kind == TokenKind::end_of_file || is_word("end") || is_word("else")) {
        return body;
      }
      body.push_back(parse_statement());
    }
  }

  void close_block(const char* what, Place begun) {
    if (!is_word("end")) {
      expected(std::string("'end' to close the ") + what + " begun at " + where(begun));
    }
    advance();
    expect_end_of_line("'end'");
  }

  // ---- statements

  Statement parse_statement() {
    Statement statement;
    statement.place = current_.place;
    if (is_word("let")) {
      advance();
      const Place name_place = current_.place;
      const std::string name = expect_new_name("let");
      expect_symbol("=", "'=' after the name " + quoted(name));
      statement.kind = StatementKind::let;
      statement.expression = parse_expression();
      statement.slot = next_slot_++;
      // Defined after its value, so that `let a = a + 1` is refused.
      scopes_.back().push_back(Local{name, statement.slot, statement.expression->type,
                                     statement.expression->length, name_place});
      expect_end_of_line("the value of " + quoted(name));
    } else if (is_word("if")) {
      return parse_if(1);
    } else if (is_word("stop")) {
      advance();
      statement.kind = StatementKind::stop;
      expect_end_of_line("'stop'");
    } else if (is_word("info") || is_word("warn") || is_word("error")) {
      const std::string word = current_.text;
      statement.kind = StatementKind::message;
      statement.level = word == "info"   ? LIVE_LOG_INFO
                        : word == "warn" ? LIVE_LOG_WARNING
                                         : LIVE_LOG_ERROR;
      statement.fails = word == "error";
      advance();
      statement.expression = parse_expression();
      const Type type = statement.expression->type;
      if (type != Type::text && type != Type::number && type != Type::boolean) {
        fail(statement.expression->begin,
             "expected a text (or a number) to say after '" + word + "', found " + type_name(type));
      }
      expect_end_of_line("the message");
    } else if (is_word("task")) {
      statement.kind = StatementKind::task;
      statement.task = parse_task();
    } else if (is_word("kill")) {
      advance();
      statement.kind = StatementKind::kill;
      statement.target = expect_name("the name of the task to kill");
      if (is_word("at")) {
        advance();
        statement.expression = number_expression("the time after 'at'");
      }
      expect_end_of_line("the task to kill");
    } else {
      expected("a statement (let, if, task, kill, stop, info, warn or error) or 'end'");
    }
    return statement;
  }

  // `if` (or the `if` of an `else if`) up to its `end`; an `else if` shares the `end` of the
  // `if` it continues, so it is parsed as an `if` inside the `else`.
  Statement parse_if(uint32_t depth) {
    Statement statement;
    statement.kind = StatementKind::if_then;
    statement.place = current_.place;
    if (block_depth_ + depth > kMaxBlockDepth) {
      fail(current_.place, "expected ifs nested " + std::to_string(kMaxBlockDepth) +
                               " deep at most (an else if counts as one more), found more");
    }
    advance();
    statement.expression = parse_expression();
    if (statement.expression->type != Type::boolean) {
      fail(statement.expression->begin, std::string("expected a condition (true or false, like "
                                                    "a comparison) after 'if', found ") +
                                            type_name(statement.expression->type));
    }
    expect_end_of_line("the condition");
    block_depth_ += depth;
    statement.then_body = scoped_block();
    if (is_word("else")) {
      advance();
      if (is_word("if")) {
        statement.else_body.push_back(parse_if(1));
        block_depth_ -= depth;
        return statement;
      }
      expect_end_of_line("'else'");
      statement.else_body = scoped_block();
      if (is_word("else")) expected("'end' to close the 'if' begun at " + where(statement.place));
    }
    block_depth_ -= depth;
    close_block("'if'", statement.place);
    return statement;
  }

  std::vector<Statement> scoped_block() {
    scopes_.emplace_back();
    std::vector<Statement> body = parse_block();
    scopes_.pop_back();
    return body;
  }

  std::unique_ptr<Expr> number_expression(const std::string& what) {
    std::unique_ptr<Expr> expression = parse_expression();
    if (expression->type != Type::number) {
      fail(expression->begin,
           "expected a number as " + what + ", found " + type_name(expression->type));
    }
    return expression;
  }

  std::unique_ptr<TaskStatement> parse_task() {
    auto task = std::make_unique<TaskStatement>();
    advance();
    task->name = expect_name("the task's name after 'task'");
    expect_symbol(":", "':' after the task's name (task walk: playback ...)");
    task->mcm = expect_name("an MCM id after ':' (playback, ik, ...)");
    std::vector<std::pair<std::string, Place>> given;
    while (!at_end_of_line()) {
      if (is_word("with")) {
        parse_params(*task);
        break;
      }
      if (!at_field()) {
        expected(
            "a task field (bones, start, end, after, priority, weight, fade_in, fade_out, "
            "character), 'with' and the MCM's parameters, or the end of the line");
      }
      const std::string field = current_.text;
      for (const auto& [name, place] : given) {
        if (name == field) {
          fail(current_.place, "expected each task field once, found " + quoted(field) +
                                   " again (first at " + where(place) + ")");
        }
      }
      given.emplace_back(field, current_.place);
      advance();
      parse_field(field, *task);
      if (is_symbol(",")) advance();
    }
    expect_end_of_line("the task");
    return task;
  }

  void parse_field(const std::string& field, TaskStatement& task) {
    if (field == "bones") {
      for (;;) {
        if ((is_word() && (at_field() || is_word("with"))) ||
            (current_.kind != TokenKind::word && current_.kind != TokenKind::text)) {
          expected("a bone or group name after 'bones'");
        }
        task.bones.push_back(current_.text);
        advance();
        if (!is_symbol(",")) return;
        advance();
        // The comma was the one between fields.
        if (at_field() || is_word("with") || at_end_of_line()) return;
      }
    }
    if (field == "start") {
      task.start = number_expression("the start");
    } else if (field == "end") {
      if (is_word("open")) {
        advance();
      } else {
        task.end = number_expression("the end (or open)");
      }
    } else if (field == "after") {
      task.after = expect_name("the name of a task after 'after'");
    } else if (field == "priority") {
      if (is_word("low")) {
        task.priority = LIVE_PRIORITY_LOW;
      } else if (is_word("medium")) {
        task.priority = LIVE_PRIORITY_MEDIUM;
      } else if (is_word("high")) {
        task.priority = LIVE_PRIORITY_HIGH;
      } else if (is_word("base")) {
        task.priority = LIVE_PRIORITY_BASE;
      } else {
        expected("base, low, medium or high after 'priority'");
      }
      advance();
    } else if (field == "weight") {
      parse_weight(task);
    } else if (field == "fade_in") {
      task.fade_in = number_expression("the fade-in");
    } else if (field == "fade_out") {
      task.fade_out = number_expression("the fade-out");
    } else if (field == "character") {
      task.character = parse_expression();
      if (task.character->type != Type::text) {
        fail(task.character->begin, std::string("expected a character's name as a text, found ") +
                                        type_name(task.character->type));
      }
    }
  }

  // weight VALUE | weight constant|rise|ease_in|bell [VALUE] | weight keys [u, w, u, w, ...]
  void parse_weight(TaskStatement& task) {
    if (is_word("keys")) {
      advance();
      task.weight_shape = LIVE_WEIGHT_KEYS;
      task.weight = parse_expression();
      if (task.weight->type != Type::numbers || task.weight->length % 2 != 0) {
        fail(task.weight->begin,
             std::string("expected a list of (u, weight) pairs, [u, w, u, w, ...], after 'keys', "
                         "found ") +
                 (task.weight->type == Type::numbers
                      ? "a list of " + std::to_string(task.weight->length) + " numbers"
                      : type_name(task.weight->type)));
      }
      return;
    }
    if (is_word() && among(kShapes, current_.text)) {
      const std::string shape = current_.text;
      task.weight_shape = shape == "constant" ? LIVE_WEIGHT_CONSTANT
                          : shape == "rise"   ? LIVE_WEIGHT_RISE
                          : shape == "bell"   ? LIVE_WEIGHT_BELL
                                              : LIVE_WEIGHT_EASE_IN;
      advance();
      if (at_end_of_line() || at_field() || is_word("with") || is_symbol(",")) return;
    }
    task.weight = number_expression("the weight");
  }

  void parse_params(TaskStatement& task) {
    advance();  // with
    if (at_end_of_line()) expected("a parameter name after 'with'");
    while (!at_end_of_line()) {
      // A line that begins with `with` goes on with the parameters.
      if (is_word("with")) {
        advance();
        continue;
      }
      if (!is_word()) expected("a parameter name");
      Param param;
      param.id = current_.text;
      param.place = current_.place;
      for (const Param& other : task.params) {
        if (other.id == param.id) {
          fail(param.place, "expected each parameter once, found " + quoted(param.id) +
                                " again (first at " + where(other.place) + ")");
        }
      }
      advance();
      param.value = parse_expression();
      const Type type = param.value->type;
      if (type != Type::number && type != Type::boolean && type != Type::text &&
          type != Type::numbers && type != Type::texts) {
        fail(param.value->begin,
             "expected a number, a text, true or false, or a list as the value of " +
                 quoted(param.id) + ", found " + type_name(type) + " (its name is .name)");
      }
      task.params.push_back(std::move(param));
      if (is_symbol(",")) advance();
    }
  }

  // ---- expressions

  // Counts the parser's recursion, which parentheses deepen without adding nodes.
  struct DepthGuard {
    DepthGuard(Parser& parser, Place place) : parser(parser) {
      if (++parser.expression_depth_ > kMaxExpressionDepth) {
        fail(place, "expected an expression nested " + std::to_string(kMaxExpressionDepth) +
                        " levels deep at most, found more");
      }
    }
    ~DepthGuard() { --parser.expression_depth_; }
    Parser& parser;
  };

  static std::unique_ptr<Expr> node(ExprKind kind, Type type, Place place) {
    auto expression = std::make_unique<Expr>();
    expression->kind = kind;
    expression->type = type;
    expression->place = place;
    expression->begin = place;
    return expression;
  }

  static void add_operand(Expr& parent, std::unique_ptr<Expr> operand) {
    parent.depth = std::max(parent.depth, operand->depth + 1);
    if (parent.depth > kMaxExpressionDepth) {
      fail(parent.place, "expected an expression nested " + std::to_string(kMaxExpressionDepth) +
                             " levels deep at most, found more");
    }
    parent.operands.push_back(std::move(operand));
  }

  std::unique_ptr<Expr> parse_expression() {
    const DepthGuard guard(*this, current_.place);
    return parse_or();
  }

  std::unique_ptr<Expr> parse_or() {
    std::unique_ptr<Expr> left = parse_and();
    while (is_word("or")) {
      const Place place = current_.place;
      advance();
      left = binary(BinaryOp::logical_or, "or", place, std::move(left), parse_and());
    }
    return left;
  }

  std::unique_ptr<Expr> parse_and() {
    std::unique_ptr<Expr> left = parse_not();
    while (is_word("and")) {
      const Place place = current_.place;
      advance();
      left = binary(BinaryOp::logical_and, "and", place, std::move(left), parse_not());
    }
    return left;
  }

  std::unique_ptr<Expr> parse_not() {
    if (!is_word("not")) return parse_comparison();
    const Place place = current_.place;
    const DepthGuard guard(*this, place);
    advance();
    std::unique_ptr<Expr> operand = parse_not();
    if (operand->type != Type::boolean) {
      fail(operand->begin,
           std::string("expected true or false after 'not', found ") + type_name(operand->type));
    }
    auto expression = node(ExprKind::logical_not, Type::boolean, place);
    add_operand(*expression, std::move(operand));
    return expression;
  }

  std::unique_ptr<Expr> parse_comparison() {
    std::unique_ptr<Expr> left = parse_sum();
    static constexpr std::array<std::pair<const char*, BinaryOp>, 6> kComparisons = {{
        {"<", BinaryOp::less},
        {"<=", BinaryOp::less_equal},
        {">", BinaryOp::greater},
        {">=", BinaryOp::greater_equal},
        {"==", BinaryOp::equal},
        {"!=", BinaryOp::not_equal},
    }};
    for (const auto& [symbol, op] : kComparisons) {
      if (!is_symbol(symbol)) continue;
      const Place place = current_.place;
      advance();
      left = binary(op, symbol, place, std::move(left), parse_sum());
      for (const auto& [next, unused] : kComparisons) {
        static_cast<void>(unused);
        if (is_symbol(next)) {
          expected("one comparison at a time (join them with 'and')");
        }
      }
      break;
    }
    return left;
  }

  std::unique_ptr<Expr> parse_sum() {
    std::unique_ptr<Expr> left = parse_product();
    while (is_symbol("+") || is_symbol("-")) {
      const bool add = is_symbol("+");
      const Place place = current_.place;
      advance();
      left = binary(add ? BinaryOp::add : BinaryOp::subtract, add ? "+" : "-", place,
                    std::move(left), parse_product());
    }
    return left;
  }

  std::unique_ptr<Expr> parse_product() {
    std::unique_ptr<Expr> left = parse_unary();
    while (is_symbol("*") || is_symbol("/")) {
      const bool multiply = is_symbol("*");
      const Place place = current_.place;
      advance();
      left = binary(multiply ? BinaryOp::multiply : BinaryOp::divide, multiply ? "*" : "/", place,
                    std::move(left), parse_unary());
    }
    return left;
  }

  std::unique_ptr<Expr> parse_unary() {
    if (!is_symbol("-")) return parse_postfix();
    const Place place = current_.place;
    const DepthGuard guard(*this, place);
    advance();
    std::unique_ptr<Expr> operand = parse_unary();
    if (operand->type != Type::number) {
      fail(operand->begin,
           std::string("expected a number after '-', found ") + type_name(operand->type));
    }
    auto expression = node(ExprKind::negate, Type::number, place);
    add_operand(*expression, std::move(operand));
    return expression;
  }

  std::unique_ptr<Expr> binary(BinaryOp op, const char* symbol, Place place,
                               std::unique_ptr<Expr> left, std::unique_ptr<Expr> right) {
    const Type a = left->type, b = right->type;
    Type result = Type::number;
    bool fits = false;
    switch (op) {
      case BinaryOp::add:
        if (a == Type::number && b == Type::number) {
          fits = true;
        } else if ((a == Type::text &&
                    (b == Type::text || b == Type::number || b == Type::boolean)) ||
                   (b == Type::text && (a == Type::number || a == Type::boolean))) {
          fits = true;
          result = Type::text;
        }
        break;
      case BinaryOp::subtract:
      case BinaryOp::multiply:
      case BinaryOp::divide:
        fits = a == Type::number && b == Type::number;
        break;
      case BinaryOp::less:
      case BinaryOp::less_equal:
      case BinaryOp::greater:
      case BinaryOp::greater_equal:
        fits = a == Type::number && b == Type::number;
        result = Type::boolean;
        break;
      case BinaryOp::equal:
      case BinaryOp::not_equal:
        fits = a == b && (a == Type::number || a == Type::boolean || a == Type::text);
        result = Type::boolean;
        break;
      case BinaryOp::logical_and:
      case BinaryOp::logical_or:
        fits = a == Type::boolean && b == Type::boolean;
        result = Type::boolean;
        break;
    }
    if (!fits) {
      const char* wanted = op == BinaryOp::add
                               ? "two numbers, or a text and a text, number or true/false"
                           : op == BinaryOp::equal || op == BinaryOp::not_equal
                               ? "two numbers, two texts or two of true/false"
                           : op == BinaryOp::logical_and || op == BinaryOp::logical_or
                               ? "true or false on both sides"
                               : "two numbers";
      fail(place, std::string("expected ") + wanted + " around '" + symbol + "', found " +
                      type_name(a) + " and " + type_name(b));
    }
    auto expression = node(ExprKind::binary, result, place);
    expression->begin = left->begin;
    expression->op = op;
    add_operand(*expression, std::move(left));
    add_operand(*expression, std::move(right));
    return expression;
  }

  std::unique_ptr<Expr> parse_postfix() {
    std::unique_ptr<Expr> expression = parse_primary();
    while (is_symbol(".")) {
      advance();
      if (!is_word()) expected("a field name after '.'");
      expression = field(std::move(expression));
    }
    return expression;
  }

  // The field current_ names of `base`.
  std::unique_ptr<Expr> field(std::unique_ptr<Expr> base) {
    struct Field {
      const char* name;
      FieldKind kind;
      Type type;
      uint32_t offset;
    };
    static constexpr Field kCharacter[] = {{"name", FieldKind::name, Type::text, 0},
                                           {"position", FieldKind::vector_at, Type::numbers, 0},
                                           {"heading", FieldKind::number_at, Type::number, 3},
                                           {"root_height", FieldKind::number_at, Type::number, 4}};
    static constexpr Field kObject[] = {{"name", FieldKind::name, Type::text, 0},
                                        {"position", FieldKind::vector_at, Type::numbers, 0},
                                        {"size", FieldKind::vector_at, Type::numbers, 3},
                                        {"shape", FieldKind::shape, Type::text, 0}};
    static constexpr Field kClip[] = {
        {"name", FieldKind::name, Type::text, 0},
        {"duration", FieldKind::number_at, Type::number, 0},
        {"root_displacement", FieldKind::vector_at, Type::numbers, 1}};
    static constexpr Field kVector[] = {{"x", FieldKind::number_at, Type::number, 0},
                                        {"y", FieldKind::number_at, Type::number, 1},
                                        {"z", FieldKind::number_at, Type::number, 2}};
    const Field* begin = nullptr;
    size_t count = 0;
    const char* listed = "";
    switch (base->type) {
      case Type::character:
        begin = kCharacter, count = std::size(kCharacter);
        listed = "a character's field (name, position, heading, root_height)";
        break;
      case Type::object:
        begin = kObject, count = std::size(kObject);
        listed = "an object's field (name, position, size, shape)";
        break;
      case Type::clip:
        begin = kClip, count = std::size(kClip);
        listed = "a clip's field (name, duration, root_displacement)";
        break;
      case Type::numbers:
        begin = kVector, count = std::size(kVector);
        listed = "x, y or z";
        break;
      default:
        fail(current_.place, std::string("expected a character, an object, a clip or a list of "
                                         "numbers before '.', found ") +
                                 type_name(base->type));
    }
    const std::string name = current_.text;
    const Field* found =
        std::find_if(begin, begin + count, [&](const Field& f) { return name == f.name; });
    if (found == begin + count) expected(listed);
    if (base->type == Type::numbers && found->offset >= base->length) {
      fail(current_.place, "expected a list of at least " + std::to_string(found->offset + 1) +
                               " numbers before ." + name + ", found one of " +
                               std::to_string(base->length));
    }
    auto expression = node(ExprKind::field, found->type, current_.place);
    expression->begin = base->begin;
    expression->field = found->kind;
    expression->slot = found->offset;
    expression->length = found->type == Type::numbers ? 3 : 0;
    add_operand(*expression, std::move(base));
    advance();
    return expression;
  }

  std::unique_ptr<Expr> parse_primary() {
    const Place place = current_.place;
    switch (current_.kind) {
      case TokenKind::number: {
        auto expression = node(ExprKind::literal, Type::number, place);
        expression->value.number = current_.number;
        advance();
        return expression;
      }
      case TokenKind::text: {
        auto expression = node(ExprKind::literal, Type::text, place);
        expression->value.type = Type::text;
        expression->value.text = current_.text;
        advance();
        return expression;
      }
      case TokenKind::symbol:
        if (is_symbol("(")) {
          advance();
          std::unique_ptr<Expr> inner = parse_expression();
          expect_symbol(")", "')' to close the '(' at " + where(place));
          inner->begin = place;
          return inner;
        }
        if (is_symbol("[")) return parse_list();
        break;
      case TokenKind::word: {
        const std::string name = current_.text;
        if (name == "true" || name == "false") {
          auto expression = node(ExprKind::literal, Type::boolean, place);
          expression->value.type = Type::boolean;
          expression->value.number = name == "true" ? 1 : 0;
          advance();
          return expression;
        }
        if (is_reserved(name) && !among(kFunctions, name) && name != "character") break;
        advance();
        if (is_symbol("(")) return parse_call(name, place);
        return resolve(name, place);
      }
      default:
        break;
    }
    expected("a value (a number, a text in quotes, a name, '(' or '[')");
  }

  std::unique_ptr<Expr> parse_list() {
    const Place place = current_.place;
    advance();
    auto expression = node(ExprKind::list, Type::numbers, place);
    if (is_symbol("]")) expected("a value in the list (a list is never empty)");
    for (;;) {
      std::unique_ptr<Expr> element = parse_expression();
      if (expression->operands.empty()) {
        if (element->type != Type::number && element->type != Type::text) {
          fail(element->begin, std::string("expected numbers or texts in a list, found ") +
                                   type_name(element->type));
        }
        expression->type = element->type == Type::number ? Type::numbers : Type::texts;
      } else if (element->type != expression->operands[0]->type) {
        fail(element->begin, std::string("expected ") + type_name(expression->operands[0]->type) +
                                 " like the list's first element, found " +
                                 type_name(element->type));
      }
      add_operand(*expression, std::move(element));
      if (is_symbol("]")) break;
      expect_symbol(",", "',' or ']' to close the '[' at " + where(place));
    }
    advance();
    expression->length = static_cast<uint32_t>(expression->operands.size());
    return expression;
  }

  std::unique_ptr<Expr> parse_call(const std::string& name, Place place) {
    struct Function {
      const char* name;
      Builtin builtin;
      uint32_t min_arguments;  // max is the same, except for min and max
      Type argument;
      Type result;
    };
    static constexpr Function kTable[] = {
        {"sqrt", Builtin::sqrt, 1, Type::number, Type::number},
        {"atan2", Builtin::atan2, 2, Type::number, Type::number},
        {"min", Builtin::min, 2, Type::number, Type::number},
        {"max", Builtin::max, 2, Type::number, Type::number},
        {"abs", Builtin::abs, 1, Type::number, Type::number},
        {"sin", Builtin::sin, 1, Type::number, Type::number},
        {"cos", Builtin::cos, 1, Type::number, Type::number},
        {"object", Builtin::object, 1, Type::text, Type::object},
        {"clip", Builtin::clip, 1, Type::text, Type::clip},
    };
    const Function* function = std::find_if(std::begin(kTable), std::end(kTable),
                                            [&](const Function& f) { return name == f.name; });
    if (function == std::end(kTable)) {
      fail(place,
           "expected a function (sqrt, atan2, min, max, abs, sin, cos, object, clip), "
           "found " +
               quoted(name));
    }
    if ((function->builtin == Builtin::object || function->builtin == Builtin::clip) &&
        !in_order_) {
      fail(place, "expected a value known when the script loads, found " + quoted(name) +
                      "(), which reads the scene: a constant cannot");
    }
    auto expression = node(ExprKind::call, function->result, place);
    expression->builtin = function->builtin;
    advance();  // (
    if (!is_symbol(")")) {
      for (;;) {
        std::unique_ptr<Expr> argument = parse_expression();
        if (argument->type != function->argument) {
          fail(argument->begin, std::string("expected ") + type_name(function->argument) + " for " +
                                    name + "(), found " + type_name(argument->type));
        }
        add_operand(*expression, std::move(argument));
        if (!is_symbol(",")) break;
        advance();
      }
    }
    expect_symbol(")", "')' to close the '(' of " + name + "()");
    const size_t count = expression->operands.size();
    const bool variadic = function->builtin == Builtin::min || function->builtin == Builtin::max;
    if (count < function->min_arguments || (!variadic && count > function->min_arguments)) {
      fail(place, "expected " + std::string(variadic ? "at least " : "") +
                      std::to_string(function->min_arguments) +
                      (function->min_arguments == 1 ? " value" : " values") + " for " + name +
                      "(), found " + std::to_string(count));
    }
    return expression;
  }

  std::unique_ptr<Expr> resolve(const std::string& name, Place place) {
    if (const Local* local = find_local(name)) {
      auto expression = node(ExprKind::variable, local->type, place);
      expression->slot = local->slot;
      expression->length = local->length;
      return expression;
    }
    if (name == "object" || name == "character") {
      if (!in_order_) {
        fail(place, "expected a value known when the script loads, found " + quoted(name) +
                        ", which reads the scene: a constant cannot");
      }
      if (name == "character") return node(ExprKind::character, Type::character, place);
      if (object_missing_) {
        fail(place, "expected object(\"name\"): the pattern " + quoted(*object_missing_) +
                        " has no <object> (nor 'with object') for 'object' to be");
      }
      return node(ExprKind::variable, Type::object, place);  // slot 0
    }
    if (const Constant* constant = find_constant(name)) {
      auto expression = node(ExprKind::literal, constant->value.type, place);
      expression->value = constant->value;
      expression->length = constant->length;
      return expression;
    }
    if (among(kFunctions, name)) {
      fail(current_.place,
           "expected '(' after the function " + quoted(name) + ", found " + describe(current_));
    }
    std::string hint;
    auto same_ignoring_case = [&](const std::string& other) {
      return other.size() == name.size() &&
             std::equal(other.begin(), other.end(), name.begin(), [](char a, char b) {
               return std::tolower(static_cast<unsigned char>(a)) ==
                      std::tolower(static_cast<unsigned char>(b));
             });
    };
    for (const Constant& constant : constants_) {
      if (same_ignoring_case(constant.name))
        hint = " (names are case-sensitive: " + constant.name + "?)";
    }
    fail(place, "expected a name defined above (by const or let), found " + quoted(name) + hint);
  }

  const std::string& file_;
  Lexer lexer_;
  Token current_;
  std::vector<Constant> constants_;
  std::vector<std::vector<Local>> scopes_;
  bool in_order_ = false;
  std::optional<std::string> object_missing_;  // a pattern of this order without an object
  uint32_t next_slot_ = 1;
  uint32_t block_depth_ = 0;
  uint32_t expression_depth_ = 0;
};

}  // namespace

const char* type_name(Type type) {
  switch (type) {
    case Type::number:
      return "a number";
    case Type::boolean:
      return "true or false";
    case Type::text:
      return "a text";
    case Type::numbers:
      return "a list of numbers";
    case Type::texts:
      return "a list of texts";
    case Type::character:
      return "a character";
    case Type::object:
      return "an object";
    case Type::clip:
      return "a clip";
  }
  return "a value";
}

std::unique_ptr<Script> parse_script(const std::string& file, std::string_view source) {
  return Parser(file, source).parse();
}

}  // namespace live::livescript
