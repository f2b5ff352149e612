// livescript's checked syntax tree, shared by the parser (parser.cpp), which builds and types
// it, and the interpreter (interpreter.cpp), which runs it. Every expression's type is known when
// the script loads, so a run can fail only on what the scene or the arithmetic says.
#ifndef LIVE_LIVESCRIPT_AST_HPP
#define LIVE_LIVESCRIPT_AST_HPP

#include <memory>
#include <string>
#include <vector>

#include "livescript.hpp"

namespace live::livescript {

struct Place {
  uint32_t line = 0;
  uint32_t column = 0;
};

enum class Type : uint8_t { number, boolean, text, numbers, texts, character, object, clip };

// "a number", "true or false", ...: for messages.
const char* type_name(Type type);

// A value at run time. Records keep their fields in `numbers` (see FieldKind):
// character: position x, y, z, heading, root_height; object: position x, y, z, size x, y, z (and
// texts[0] its shape); clip: duration, root_displacement x, y, z. `text` holds their name.
struct Value {
  Type type = Type::number;
  double number = 0;  // number; boolean as 0 or 1
  std::string text;
  std::vector<double> numbers;
  std::vector<std::string> texts;
};

enum class ExprKind : uint8_t {
  literal,    // value
  variable,   // slot
  character,  // the first character, read from the scene
  field,      // operands[0] . field
  call,       // builtin(operands...)
  negate,
  logical_not,
  binary,  // operands[0] op operands[1]
  list     // [operands...]
};

enum class Builtin : uint8_t { sqrt, atan2, min, max, abs, sin, cos, object, clip };

enum class BinaryOp : uint8_t {
  add,
  subtract,
  multiply,
  divide,
  less,
  less_equal,
  greater,
  greater_equal,
  equal,
  not_equal,
  logical_and,
  logical_or
};

enum class FieldKind : uint8_t {
  name,       // the record's text
  shape,      // an object's texts[0]
  number_at,  // numbers[offset]
  vector_at   // numbers[offset .. offset + 3)
};

struct Expr {
  ExprKind kind = ExprKind::literal;
  Type type = Type::number;  // of the result
  uint32_t length = 0;       // Type::numbers and Type::texts: how many
  uint32_t depth = 1;        // of the tree below, itself included
  Place place;               // where a run-time error points: its operator or first token
  Place begin;               // where it begins, for errors about the whole (its type)
  Value value;               // literal
  uint32_t slot = 0;         // variable: its slot; field: its offset
  Builtin builtin = Builtin::sqrt;
  BinaryOp op = BinaryOp::add;
  FieldKind field = FieldKind::name;
  std::vector<std::unique_ptr<Expr>> operands;
};

struct Param {
  std::string id;
  Place place;
  std::unique_ptr<Expr> value;
};

struct TaskStatement {
  std::string name;
  std::string mcm;
  std::vector<std::string> bones;
  std::unique_ptr<Expr> character;  // null: the first
  std::unique_ptr<Expr> start;      // null: 0
  std::unique_ptr<Expr> end;        // null: open
  std::string after;
  live_priority priority = LIVE_PRIORITY_LOW;
  live_weight_shape weight_shape = LIVE_WEIGHT_CONSTANT;
  std::unique_ptr<Expr> weight;  // the value, or the keys; null: 1
  std::unique_ptr<Expr> fade_in;
  std::unique_ptr<Expr> fade_out;
  std::vector<Param> params;
};

enum class StatementKind : uint8_t { let, if_then, stop, message, task, kill };

struct Statement {
  StatementKind kind = StatementKind::stop;
  Place place;
  uint32_t slot = 0;                     // let
  std::unique_ptr<Expr> expression;      // let's value, if's condition, message's text, kill's time
  live_log_level level = LIVE_LOG_INFO;  // message
  bool fails = false;                    // message: `error` ends the order as failed
  std::vector<Statement> then_body;
  std::vector<Statement> else_body;
  std::unique_ptr<TaskStatement> task;
  std::string target;  // kill
};

struct Pattern {
  std::string text;  // normalised, as listed ("walk to <object>")
  Place place;
  bool has_object = false;    // text is prefix <object> suffix
  std::string prefix;         // "walk to "
  std::string suffix;         // ""
  bool binds_object = false;  // `with object "chair"`
  std::string bound_object;
  Place bound_place;
};

struct Order {
  Place place;
  std::vector<Pattern> patterns;
  std::vector<Statement> body;
  uint32_t slot_count = 0;  // slot 0 is `object`
};

struct Script {
  std::string file;
  std::vector<Order> orders;
};

// Parses and checks a script; throws ScriptError on the first error.
std::unique_ptr<Script> parse_script(const std::string& file, std::string_view source);

// An error at a place of the script, for the diagnostic that reports it.
struct ScriptError {
  Place place;
  std::string message;
};

// Evaluates a constant's expression (no scene, no variables) when the script loads; throws
// ScriptError on a division by zero and the like.
Value evaluate_constant(const Expr& expression);

// Runs one order whose pattern matched, `object` bound (or not) in slot 0.
Outcome run_order(const Script& script, const Order& order, std::optional<ObjectInfo> object,
                  Environment& environment);

// Formats a number as messages show it: 30, 0.5, 1e-06.
std::string format_number(double value);

}  // namespace live::livescript

#endif  // LIVE_LIVESCRIPT_AST_HPP
