#include "live/host/params.hpp"

namespace live {

ParamSet ParamSet::defaults(const live_mcm_descriptor& descriptor) {
  ParamSet set;
  for (uint32_t i = 0; i < descriptor.param_count; ++i) {
    const live_param_info& info = descriptor.params[i];
    Value value;
    value.id = info.id;
    value.type = info.type;
    value.number = info.default_value;
    if (info.default_text != nullptr) value.text = info.default_text;
    if (info.default_numbers != nullptr) {
      value.numbers.assign(info.default_numbers, info.default_numbers + info.default_number_count);
    }
    set.values_.push_back(std::move(value));
  }
  return set;
}

ParamSet::Value* ParamSet::find(std::string_view id) {
  for (Value& value : values_) {
    if (value.id == id) return &value;
  }
  return nullptr;
}

const ParamSet::Value* ParamSet::find(std::string_view id) const {
  return const_cast<ParamSet*>(this)->find(id);
}

const live_param_set& ParamSet::c_set() const {
  c_values_.clear();
  c_texts_.assign(values_.size(), {});
  for (size_t i = 0; i < values_.size(); ++i) {
    const Value& value = values_[i];
    for (const std::string& text : value.texts)
      c_texts_[i].push_back(text.c_str());
    live_param_value c{};
    c.id = value.id.c_str();
    c.type = value.type;
    c.number = value.number;
    c.text = value.text.c_str();
    c.numbers = value.numbers.data();
    c.number_count = static_cast<uint32_t>(value.numbers.size());
    c.texts = c_texts_[i].data();
    c.text_count = static_cast<uint32_t>(c_texts_[i].size());
    c_values_.push_back(c);
  }
  c_set_ = live_param_set{static_cast<uint32_t>(c_values_.size()), c_values_.data()};
  return c_set_;
}

}  // namespace live
