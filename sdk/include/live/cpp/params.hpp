// LIVE SDK, C++ layer: building parameter declarations and checking values against them.
//
// Header-only, C++17. The host checks task files with these same functions, so a plugin that
// uses this layer refuses exactly what the host refuses, with the same words.
#ifndef LIVE_CPP_PARAMS_HPP
#define LIVE_CPP_PARAMS_HPP

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "../params.h"

namespace live::sdk {

// Writes a failure into a caller's live_error (which may be NULL) and returns `status`, so that
// `return fail(error, LIVE_ERROR_INVALID_PARAMETER, "speed", "must be positive");` reads well.
inline live_status fail(live_error* error, live_status status, const char* param,
                        const std::string& message) {
  if (error != nullptr) {
    std::snprintf(error->message, sizeof error->message, "%s", message.c_str());
    std::snprintf(error->param, sizeof error->param, "%s", param != nullptr ? param : "");
  }
  return status;
}

inline const char* param_type_name(uint32_t type) {
  switch (type) {
    case LIVE_PARAM_BOOL:
      return "a boolean";
    case LIVE_PARAM_INT:
      return "a whole number";
    case LIVE_PARAM_FLOAT:
      return "a number";
    case LIVE_PARAM_CHOICE:
      return "one of the choices";
    case LIVE_PARAM_STRING:
      return "a text";
    case LIVE_PARAM_FLOAT_ARRAY:
      return "an array of numbers";
    case LIVE_PARAM_STRING_LIST:
      return "a list of texts";
    default:
      return "an unknown type";
  }
}

// Formats a number the way people write it: 30, 0.5, 1e-06.
inline std::string format_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

inline std::string describe_bounds(const live_param_info& info) {
  // Appended piece by piece: GCC 12 gives a false -Wrestrict on "literal" + std::string&&.
  std::string text = "[";
  text += format_number(info.min_value);
  text += ", ";
  text += format_number(info.max_value);
  text += "]";
  if (info.unit != nullptr && info.unit[0] != '\0') {
    text += " ";
    text += info.unit;
  }
  return text;
}

// The choices of a CHOICE parameter, as `XYZ, XZY, ...`.
inline std::string describe_choices(const live_param_info& info) {
  std::string text;
  for (uint32_t i = 0; i < info.choice_count; ++i) {
    if (i > 0) text += ", ";
    text += info.choices[i];
  }
  return text;
}

inline bool is_choice(const live_param_info& info, const char* text) {
  for (uint32_t i = 0; i < info.choice_count; ++i) {
    if (text != nullptr && std::strcmp(info.choices[i], text) == 0) return true;
  }
  return false;
}

// What a FLOAT_ARRAY takes, in words: "3 numbers", "0 to 8 elements of 4 numbers".
inline std::string describe_array_shape(const live_param_info& info) {
  const uint32_t tuple = info.tuple_size == 0 ? 1 : info.tuple_size;
  const std::string count =
      info.min_count == info.max_count
          ? std::to_string(info.min_count)
          : std::to_string(info.min_count) + " to " + std::to_string(info.max_count);
  if (tuple == 1) return count + " numbers";
  if (info.max_count == 1 && info.min_count == 1) return std::to_string(tuple) + " numbers";
  return count + " elements of " + std::to_string(tuple) + " numbers";
}

// Checks one value against its declaration. On refusal, fills `error` (message and param) and
// returns LIVE_ERROR_INVALID_PARAMETER.
inline live_status check_param_value(const live_param_info& info, const live_param_value& value,
                                     live_error* error) {
  // The message does not repeat the parameter's id: live_error.param carries it, and the host
  // shows both ("tasks[0].params.speed: expected ...").
  auto refuse = [&](const std::string& why) {
    return fail(error, LIVE_ERROR_INVALID_PARAMETER, info.id, why);
  };
  if (value.id == nullptr || std::strcmp(value.id, info.id) != 0) {
    return refuse(std::string("expected the value of '") + info.id + "', found '" +
                  (value.id != nullptr ? value.id : "(null)") + "'");
  }
  if (value.type != info.type) {
    return refuse(std::string("expected ") + param_type_name(info.type) + ", found " +
                  param_type_name(value.type));
  }
  auto in_bounds = [&](double x) {
    return std::isfinite(x) && x >= info.min_value && x <= info.max_value;
  };
  switch (info.type) {
    case LIVE_PARAM_BOOL:
      if (value.number != 0.0 && value.number != 1.0) {
        return refuse("expected true or false, found " + format_number(value.number));
      }
      return LIVE_OK;
    case LIVE_PARAM_INT:
      if (!std::isfinite(value.number) || std::floor(value.number) != value.number) {
        return refuse("expected a whole number, found " + format_number(value.number));
      }
      if (!in_bounds(value.number)) {
        return refuse("expected a value in " + describe_bounds(info) + ", found " +
                      format_number(value.number));
      }
      return LIVE_OK;
    case LIVE_PARAM_FLOAT:
      if (!in_bounds(value.number)) {
        return refuse("expected a value in " + describe_bounds(info) + ", found " +
                      format_number(value.number));
      }
      return LIVE_OK;
    case LIVE_PARAM_CHOICE:
      if (!is_choice(info, value.text)) {
        return refuse("expected one of " + describe_choices(info) + ", found \"" +
                      (value.text != nullptr ? value.text : "(null)") + "\"");
      }
      return LIVE_OK;
    case LIVE_PARAM_STRING:
      if (value.text == nullptr) return refuse("expected a text, found none");
      return LIVE_OK;
    case LIVE_PARAM_FLOAT_ARRAY: {
      const uint32_t tuple = info.tuple_size == 0 ? 1 : info.tuple_size;
      if (value.number_count > 0 && value.numbers == nullptr) {
        return refuse("the array has a count but no numbers");
      }
      const uint32_t elements = value.number_count / tuple;
      if (value.number_count % tuple != 0 || elements < info.min_count ||
          elements > info.max_count) {
        return refuse("expected " + describe_array_shape(info) + ", found " +
                      std::to_string(value.number_count) + " numbers");
      }
      for (uint32_t i = 0; i < value.number_count; ++i) {
        if (!in_bounds(value.numbers[i])) {
          return refuse("the number at index " + std::to_string(i) + ": expected a value in " +
                        describe_bounds(info) + ", found " + format_number(value.numbers[i]));
        }
      }
      return LIVE_OK;
    }
    case LIVE_PARAM_STRING_LIST:
      if (value.text_count > 0 && value.texts == nullptr) {
        return refuse("the list has a count but no texts");
      }
      if (value.text_count < info.min_count || value.text_count > info.max_count) {
        return refuse("expected " + std::to_string(info.min_count) + " to " +
                      std::to_string(info.max_count) + " entries, found " +
                      std::to_string(value.text_count));
      }
      for (uint32_t i = 0; i < value.text_count; ++i) {
        if (value.texts[i] == nullptr) {
          return refuse("the entry at index " + std::to_string(i) + " is missing");
        }
      }
      return LIVE_OK;
    default:
      return refuse("the declaration has an unknown type " + std::to_string(info.type));
  }
}

// Checks a whole set: one value per declared parameter, in declaration order.
inline live_status check_param_set(const live_param_info* infos, uint32_t info_count,
                                   const live_param_set* set, live_error* error) {
  if (set == nullptr || (set->count > 0 && set->values == nullptr)) {
    return fail(error, LIVE_ERROR_INVALID_ARGUMENT, nullptr, "no parameter set was given");
  }
  if (set->count != info_count) {
    return fail(error, LIVE_ERROR_INVALID_PARAMETER,
                set->count > info_count && set->values[info_count].id != nullptr
                    ? set->values[info_count].id
                    : nullptr,
                "expected " + std::to_string(info_count) + " parameter values, found " +
                    std::to_string(set->count));
  }
  for (uint32_t i = 0; i < info_count; ++i) {
    const live_status status = check_param_value(infos[i], set->values[i], error);
    if (status != LIVE_OK) return status;
  }
  return LIVE_OK;
}

// Checks that a declaration is consistent: an id, a known type, bounds in order, a default that
// passes its own check. Used by the validator and by the host when it loads a plugin.
inline live_status check_param_info(const live_param_info& info, live_error* error) {
  auto refuse = [&](const std::string& why) {
    return fail(
        error, LIVE_ERROR_INVALID_PARAMETER, info.id,
        std::string("parameter '") + (info.id != nullptr ? info.id : "(null)") + "': " + why);
  };
  if (info.id == nullptr || info.id[0] == '\0') return refuse("has no id");
  for (const char* c = info.id; *c != '\0'; ++c) {
    const bool ok = (*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '_';
    if (!ok) return refuse("its id may hold only a-z, 0-9 and _");
  }
  if (info.name == nullptr || info.name[0] == '\0') return refuse("has no name");
  if (info.type > LIVE_PARAM_STRING_LIST) return refuse("has an unknown type");
  const bool numeric = info.type == LIVE_PARAM_INT || info.type == LIVE_PARAM_FLOAT ||
                       info.type == LIVE_PARAM_FLOAT_ARRAY;
  if (numeric && !(info.min_value <= info.max_value)) {
    return refuse("its minimum is above its maximum");
  }
  if (info.type == LIVE_PARAM_CHOICE && (info.choice_count == 0 || info.choices == nullptr)) {
    return refuse("is a choice without choices");
  }
  if ((info.type == LIVE_PARAM_FLOAT_ARRAY || info.type == LIVE_PARAM_STRING_LIST) &&
      info.min_count > info.max_count) {
    return refuse("its minimum count is above its maximum count");
  }
  if ((info.flags & LIVE_PARAM_FLAG_REQUIRED) != 0) return LIVE_OK;
  live_param_value def{};
  def.id = info.id;
  def.type = info.type;
  def.number = info.default_value;
  def.text = info.default_text;
  def.numbers = info.default_numbers;
  def.number_count = info.default_number_count;
  live_error inner{};
  if (check_param_value(info, def, &inner) != LIVE_OK) {
    return refuse(std::string("its default is refused (") + inner.message + ")");
  }
  return LIVE_OK;
}

// Declaration builders, so that a table of parameters reads as a table.
namespace param {

constexpr live_param_info boolean(const char* id, const char* name, const char* description,
                                  bool default_value) {
  live_param_info info{};
  info.id = id;
  info.name = name;
  info.description = description;
  info.type = LIVE_PARAM_BOOL;
  info.unit = "";
  info.max_value = 1;
  info.default_value = default_value ? 1 : 0;
  return info;
}

constexpr live_param_info number(const char* id, const char* name, const char* description,
                                 double min_value, double max_value, double default_value,
                                 const char* unit) {
  live_param_info info{};
  info.id = id;
  info.name = name;
  info.description = description;
  info.type = LIVE_PARAM_FLOAT;
  info.unit = unit;
  info.min_value = min_value;
  info.max_value = max_value;
  info.default_value = default_value;
  return info;
}

constexpr live_param_info integer(const char* id, const char* name, const char* description,
                                  double min_value, double max_value, double default_value) {
  live_param_info info = number(id, name, description, min_value, max_value, default_value, "");
  info.type = LIVE_PARAM_INT;
  return info;
}

constexpr live_param_info choice(const char* id, const char* name, const char* description,
                                 const char* const* choices, uint32_t choice_count,
                                 const char* default_text) {
  live_param_info info{};
  info.id = id;
  info.name = name;
  info.description = description;
  info.type = LIVE_PARAM_CHOICE;
  info.unit = "";
  info.choices = choices;
  info.choice_count = choice_count;
  info.default_text = default_text;
  return info;
}

constexpr live_param_info text(const char* id, const char* name, const char* description,
                               const char* default_text, uint32_t hint = LIVE_PARAM_HINT_NONE) {
  live_param_info info{};
  info.id = id;
  info.name = name;
  info.description = description;
  info.type = LIVE_PARAM_STRING;
  info.hint = hint;
  info.unit = "";
  info.default_text = default_text;
  return info;
}

// An array of `tuple_size`-number elements (tuple_size 3 for a vector), between min_count and
// max_count elements, each number within [min_value, max_value].
constexpr live_param_info numbers(const char* id, const char* name, const char* description,
                                  uint32_t tuple_size, uint32_t min_count, uint32_t max_count,
                                  double min_value, double max_value, const double* default_numbers,
                                  uint32_t default_number_count, const char* unit) {
  live_param_info info{};
  info.id = id;
  info.name = name;
  info.description = description;
  info.type = LIVE_PARAM_FLOAT_ARRAY;
  info.unit = unit;
  info.min_value = min_value;
  info.max_value = max_value;
  info.tuple_size = tuple_size;
  info.min_count = min_count;
  info.max_count = max_count;
  info.default_numbers = default_numbers;
  info.default_number_count = default_number_count;
  return info;
}

constexpr live_param_info texts(const char* id, const char* name, const char* description,
                                uint32_t min_count, uint32_t max_count,
                                uint32_t hint = LIVE_PARAM_HINT_NONE) {
  live_param_info info{};
  info.id = id;
  info.name = name;
  info.description = description;
  info.type = LIVE_PARAM_STRING_LIST;
  info.hint = hint;
  info.unit = "";
  info.min_count = min_count;
  info.max_count = max_count;
  return info;
}

constexpr live_param_info required(live_param_info info) {
  info.flags |= LIVE_PARAM_FLAG_REQUIRED;
  return info;
}

}  // namespace param
}  // namespace live::sdk

#endif  // LIVE_CPP_PARAMS_HPP
