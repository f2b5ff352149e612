// livescript's interpreter: runs one matched order's checked tree against the scene. Types were
// checked when the script loaded, so what can fail here is what the scene or the arithmetic says
// (an unknown object or clip, a division by zero), what the host refuses, and the step budget.
#include <cmath>
#include <cstdio>

#include "livescript_ast.hpp"

namespace live::livescript {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Both script languages turn radians into degrees with this one factor, as Lua's math.deg does,
// so that the two give the same doubles.
constexpr double kDegreesPerRadian = 180.0 / kPi;
constexpr double kRadiansPerDegree = kPi / 180.0;

std::string quoted(const std::string& text) {
  return "\"" + text + "\"";
}

class Runner {
 public:
  Runner(const Script* script, Environment* environment, uint32_t slot_count)
      : script_(script), environment_(environment), slots_(slot_count) {}

  void bind_object(const ObjectInfo& object) { slots_[0] = object_value(object); }

  enum class Flow { next, stop, fail };

  Flow run(const std::vector<Statement>& body) {
    for (const Statement& statement : body) {
      step(statement.place);
      const Flow flow = execute(statement);
      if (flow != Flow::next) return flow;
    }
    return Flow::next;
  }

  Value evaluate(const Expr& expression) {
    step(expression.place);
    switch (expression.kind) {
      case ExprKind::literal:
        return expression.value;
      case ExprKind::variable:
        return slots_[expression.slot];
      case ExprKind::character:
        return character(expression.place);
      case ExprKind::field:
        return field(expression, evaluate(*expression.operands[0]));
      case ExprKind::call:
        return call(expression);
      case ExprKind::negate:
        return number(-evaluate(*expression.operands[0]).number);
      case ExprKind::logical_not:
        return boolean(evaluate(*expression.operands[0]).number == 0);
      case ExprKind::binary:
        return binary(expression);
      case ExprKind::list: {
        Value list;
        list.type = expression.type;
        for (const auto& element : expression.operands) {
          Value value = evaluate(*element);
          if (list.type == Type::numbers) {
            list.numbers.push_back(value.number);
          } else {
            list.texts.push_back(std::move(value.text));
          }
        }
        return list;
      }
    }
    fail(expression.place, "an expression of an unknown kind");
  }

 private:
  [[noreturn]] static void fail(Place place, std::string message) {
    throw ScriptError{place, std::move(message)};
  }

  void step(Place place) {
    if (++steps_ > kMaxSteps) {
      fail(place, "expected an order to take " + std::to_string(kMaxSteps) +
                      " steps (statements and operations) at most, found more: it stops here");
    }
  }

  Environment& environment(Place place) const {
    // Constants are evaluated without a scene; the parser lets none of them read it.
    if (environment_ == nullptr) fail(place, "a constant cannot read the scene");
    return *environment_;
  }

  static Value number(double value) {
    Value result;
    result.number = value;
    return result;
  }
  static Value boolean(bool value) {
    Value result;
    result.type = Type::boolean;
    result.number = value ? 1 : 0;
    return result;
  }
  static Value text(std::string value) {
    Value result;
    result.type = Type::text;
    result.text = std::move(value);
    return result;
  }

  static Value object_value(const ObjectInfo& object) {
    Value value;
    value.type = Type::object;
    value.text = object.name;
    value.numbers = {object.position.x, object.position.y, object.position.z,
                     object.size.x,     object.size.y,     object.size.z};
    value.texts = {object.shape};
    return value;
  }

  Value character(Place place) {
    const std::optional<CharacterInfo> found = environment(place).first_character();
    if (!found) fail(place, "expected a character in the scene, found none");
    Value value;
    value.type = Type::character;
    value.text = found->name;
    value.numbers = {found->position.x, found->position.y, found->position.z, found->heading_deg,
                     found->root_height};
    return value;
  }

  static Value field(const Expr& expression, const Value& base) {
    switch (expression.field) {
      case FieldKind::name:
        return text(base.text);
      case FieldKind::shape:
        return text(base.texts.empty() ? std::string() : base.texts[0]);
      case FieldKind::number_at:
        return number(base.numbers[expression.slot]);
      case FieldKind::vector_at: {
        Value vector;
        vector.type = Type::numbers;
        vector.numbers.assign(base.numbers.begin() + expression.slot,
                              base.numbers.begin() + expression.slot + 3);
        return vector;
      }
    }
    return Value{};
  }

  static Value finite(Place place, double value, const char* what) {
    if (!std::isfinite(value)) {
      fail(place, std::string("expected a finite number from ") + what + ", found " +
                      format_number(value));
    }
    return number(value);
  }

  Value call(const Expr& expression) {
    std::vector<Value> arguments;
    arguments.reserve(expression.operands.size());
    for (const auto& operand : expression.operands)
      arguments.push_back(evaluate(*operand));
    const Place place = expression.place;
    switch (expression.builtin) {
      case Builtin::sqrt:
        if (arguments[0].number < 0) {
          fail(expression.operands[0]->begin, "expected a number of 0 or more for sqrt(), found " +
                                                  format_number(arguments[0].number));
        }
        return number(std::sqrt(arguments[0].number));
      case Builtin::atan2:
        return number(std::atan2(arguments[0].number, arguments[1].number) * kDegreesPerRadian);
      case Builtin::min:
      case Builtin::max: {
        double result = arguments[0].number;
        for (const Value& argument : arguments) {
          result = expression.builtin == Builtin::min ? std::min(result, argument.number)
                                                      : std::max(result, argument.number);
        }
        return number(result);
      }
      case Builtin::abs:
        return number(std::fabs(arguments[0].number));
      case Builtin::sin:
        return number(std::sin(arguments[0].number * kRadiansPerDegree));
      case Builtin::cos:
        return number(std::cos(arguments[0].number * kRadiansPerDegree));
      case Builtin::object: {
        const std::optional<ObjectInfo> found = environment(place).find_object(arguments[0].text);
        if (!found) {
          fail(expression.operands[0]->begin,
               "expected an object of the scene, found " + quoted(arguments[0].text));
        }
        return object_value(*found);
      }
      case Builtin::clip: {
        const std::optional<ClipInfo> found = environment(place).find_clip(arguments[0].text);
        if (!found) {
          fail(expression.operands[0]->begin,
               "expected a clip of the first character's library, found " +
                   quoted(arguments[0].text));
        }
        Value value;
        value.type = Type::clip;
        value.text = found->name;
        value.numbers = {found->duration, found->root_displacement.x, found->root_displacement.y,
                         found->root_displacement.z};
        return value;
      }
    }
    return Value{};
  }

  static std::string as_text(const Value& value) {
    if (value.type == Type::text) return value.text;
    if (value.type == Type::boolean) return value.number != 0 ? "true" : "false";
    return format_number(value.number);
  }

  Value binary(const Expr& expression) {
    const Place place = expression.place;
    // `and` and `or` look at their right side only when they need it.
    if (expression.op == BinaryOp::logical_and || expression.op == BinaryOp::logical_or) {
      const bool left = evaluate(*expression.operands[0]).number != 0;
      if (left == (expression.op == BinaryOp::logical_or)) return boolean(left);
      return boolean(evaluate(*expression.operands[1]).number != 0);
    }
    const Value a = evaluate(*expression.operands[0]);
    const Value b = evaluate(*expression.operands[1]);
    switch (expression.op) {
      case BinaryOp::add:
        if (expression.type == Type::text) {
          std::string joined = as_text(a);
          const std::string right = as_text(b);
          if (joined.size() + right.size() > kMaxTextLength) {
            fail(place, "expected a text of " + std::to_string(kMaxTextLength) +
                            " characters at most, found " +
                            std::to_string(joined.size() + right.size()));
          }
          joined += right;
          return text(std::move(joined));
        }
        return finite(place, a.number + b.number, "'+'");
      case BinaryOp::subtract:
        return finite(place, a.number - b.number, "'-'");
      case BinaryOp::multiply:
        return finite(place, a.number * b.number, "'*'");
      case BinaryOp::divide:
        if (b.number == 0) {
          fail(place, "expected a divisor other than 0 after '/', found 0 (division by zero)");
        }
        return finite(place, a.number / b.number, "'/'");
      case BinaryOp::less:
        return boolean(a.number < b.number);
      case BinaryOp::less_equal:
        return boolean(a.number <= b.number);
      case BinaryOp::greater:
        return boolean(a.number > b.number);
      case BinaryOp::greater_equal:
        return boolean(a.number >= b.number);
      case BinaryOp::equal:
      case BinaryOp::not_equal: {
        const bool same = a.type == Type::text ? a.text == b.text : a.number == b.number;
        return boolean(same == (expression.op == BinaryOp::equal));
      }
      default:
        break;
    }
    return Value{};
  }

  Flow execute(const Statement& statement) {
    switch (statement.kind) {
      case StatementKind::let:
        slots_[statement.slot] = evaluate(*statement.expression);
        return Flow::next;
      case StatementKind::if_then:
        return run(evaluate(*statement.expression).number != 0 ? statement.then_body
                                                               : statement.else_body);
      case StatementKind::stop:
        return Flow::stop;
      case StatementKind::message: {
        Diagnostic diagnostic;
        diagnostic.level = statement.level;
        diagnostic.file = script_->file;
        diagnostic.line = statement.place.line;
        diagnostic.column = statement.place.column;
        diagnostic.message = as_text(evaluate(*statement.expression));
        environment(statement.place).report(diagnostic);
        return statement.fails ? Flow::fail : Flow::next;
      }
      case StatementKind::task:
        add_task(statement);
        return Flow::next;
      case StatementKind::kill: {
        const double time = statement.expression ? evaluate(*statement.expression).number : 0.0;
        if (auto refused = environment(statement.place).kill_task(statement.target, time)) {
          fail(statement.place,
               "the host refused to kill " + quoted(statement.target) + ": " + refused->message);
        }
        return Flow::next;
      }
    }
    return Flow::next;
  }

  double time(const std::unique_ptr<Expr>& expression, double otherwise) {
    return expression ? evaluate(*expression).number : otherwise;
  }

  void add_task(const Statement& statement) {
    const TaskStatement& task = *statement.task;
    for (const auto& [name, place] : added_) {
      if (name == task.name) {
        fail(statement.place, "expected a new task name in this order, found " + quoted(task.name) +
                                  ", which the task at " + std::to_string(place.line) + ":" +
                                  std::to_string(place.column) + " has");
      }
    }
    TaskRequest request;
    request.name = task.name;
    request.mcm = task.mcm;
    request.bones = task.bones;
    if (task.character) request.character = evaluate(*task.character).text;
    request.start = time(task.start, 0.0);
    request.end = time(task.end, HUGE_VAL);
    request.after = task.after;
    request.priority = task.priority;
    request.weight_shape = task.weight_shape;
    request.fade_in = time(task.fade_in, 0.0);
    request.fade_out = time(task.fade_out, 0.0);
    if (request.fade_in < 0 || request.fade_out < 0) {
      const Expr& fade = request.fade_in < 0 ? *task.fade_in : *task.fade_out;
      fail(fade.begin, "expected a fade of 0 s or more, found " +
                           format_number(std::min(request.fade_in, request.fade_out)));
    }
    if (task.weight) {
      Value weight = evaluate(*task.weight);
      if (task.weight_shape == LIVE_WEIGHT_KEYS) {
        request.weight_keys = std::move(weight.numbers);
        for (size_t k = 0; k < request.weight_keys.size(); k += 2) {
          const double u = request.weight_keys[k], w = request.weight_keys[k + 1];
          if (u < 0 || u > 1 || w < 0 || (k > 0 && !(u > request.weight_keys[k - 2]))) {
            fail(task.weight->begin,
                 "expected weight keys (u, weight) with u rising in [0, 1] and weights of 0 or "
                 "more, found (" +
                     format_number(u) + ", " + format_number(w) + ") as key " +
                     std::to_string(k / 2 + 1));
          }
        }
      } else {
        request.weight_value = weight.number;
        if (request.weight_value < 0) {
          fail(task.weight->begin,
               "expected a weight of 0 or more, found " + format_number(request.weight_value));
        }
      }
    }
    for (const Param& param : task.params) {
      Value value = evaluate(*param.value);
      ParamValue out;
      out.id = param.id;
      switch (value.type) {
        case Type::number:
          out.type = LIVE_PARAM_FLOAT;
          out.number = value.number;
          break;
        case Type::boolean:
          out.type = LIVE_PARAM_BOOL;
          out.number = value.number;
          break;
        case Type::text:
          out.type = LIVE_PARAM_STRING;
          out.text = std::move(value.text);
          break;
        case Type::numbers:
          out.type = LIVE_PARAM_FLOAT_ARRAY;
          out.numbers = std::move(value.numbers);
          break;
        default:
          out.type = LIVE_PARAM_STRING_LIST;
          out.texts = std::move(value.texts);
          break;
      }
      request.params.push_back(std::move(out));
    }
    if (auto refused = environment(statement.place).add_task(request)) {
      // A refusal that names a parameter points at it.
      Place place = statement.place;
      for (const Param& param : task.params) {
        if (!refused->param.empty() && param.id == refused->param) place = param.place;
      }
      fail(place, "the host refused the task " + quoted(task.name) + ": " + refused->message);
    }
    added_.emplace_back(task.name, statement.place);
  }

  const Script* script_;
  Environment* environment_;
  std::vector<Value> slots_;
  uint64_t steps_ = 0;
  std::vector<std::pair<std::string, Place>> added_;  // this run's tasks
};

}  // namespace

std::string format_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

Value evaluate_constant(const Expr& expression) {
  return Runner(nullptr, nullptr, 0).evaluate(expression);
}

Outcome run_order(const Script& script, const Order& order, std::optional<ObjectInfo> object,
                  Environment& environment) {
  Runner runner(&script, &environment, order.slot_count);
  if (object) runner.bind_object(*object);
  try {
    return runner.run(order.body) == Runner::Flow::fail ? Outcome::failed : Outcome::done;
  } catch (const ScriptError& error) {
    Diagnostic diagnostic;
    diagnostic.level = LIVE_LOG_ERROR;
    diagnostic.file = script.file;
    diagnostic.line = error.place.line;
    diagnostic.column = error.place.column;
    diagnostic.message = error.message;
    environment.report(diagnostic);
    return Outcome::failed;
  }
}

}  // namespace live::livescript
