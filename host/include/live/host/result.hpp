// Results that carry an error instead of throwing, after Jolt Physics' Result: a settings object
// builds a runtime object, or says in words why it could not.
#ifndef LIVE_HOST_RESULT_HPP
#define LIVE_HOST_RESULT_HPP

#include <string>
#include <utility>
#include <variant>

namespace live {

// A failure explained for people: where (a file, a JSON path, a bone) and what was expected.
struct Error {
  Error(std::string message_text, std::string where_field = {})
      : message(std::move(message_text)), where(std::move(where_field)) {}

  std::string message;
  // The field the error is about, relative to what was checked ("bones[1]", "params.speed"),
  // so that a file reader can name the full place ("tasks[2].bones[1]"); empty when none.
  std::string where;
};

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}
  Result(Error error) : state_(std::move(error)) {}

  bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { return std::get<0>(state_); }
  const T& value() const& { return std::get<0>(state_); }
  T&& value() && { return std::get<0>(std::move(state_)); }
  const Error& error() const { return std::get<1>(state_); }

 private:
  std::variant<T, Error> state_;
};

// For operations that return nothing but may fail.
struct Done {};
using Status = Result<Done>;
inline Status success() {
  return Done{};
}

}  // namespace live

#endif  // LIVE_HOST_RESULT_HPP
