// Parameter values owned by the host, and their C view for plugins (live/params.h).
#ifndef LIVE_HOST_PARAMS_HPP
#define LIVE_HOST_PARAMS_HPP

#include <live/mcm.h>

#include <string>
#include <string_view>
#include <vector>

namespace live {

class ParamSet {
 public:
  struct Value {
    std::string id;
    uint32_t type = LIVE_PARAM_FLOAT;
    double number = 0.0;
    std::string text;
    std::vector<double> numbers;
    std::vector<std::string> texts;
  };

  ParamSet() = default;
  // One value per declared parameter, in declaration order, each at its declared default.
  static ParamSet defaults(const live_mcm_descriptor& descriptor);

  Value* find(std::string_view id);
  const Value* find(std::string_view id) const;
  std::vector<Value>& values() { return values_; }
  const std::vector<Value>& values() const { return values_; }

  // The C view; valid until this set is changed, copied or destroyed.
  const live_param_set& c_set() const;

 private:
  std::vector<Value> values_;
  mutable std::vector<live_param_value> c_values_;
  mutable std::vector<std::vector<const char*>> c_texts_;
  mutable live_param_set c_set_{};
};

}  // namespace live

#endif  // LIVE_HOST_PARAMS_HPP
