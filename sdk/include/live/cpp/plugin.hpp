// LIVE SDK, C++ layer: write a motion generator as a small class instead of C boilerplate.
//
// Header-only, C++17. A plugin author writes:
//
//   class MyTask : public live::sdk::Task { ...evaluate()... };
//   class MyMcm : public live::sdk::Mcm {
//    public:
//     static const live_mcm_descriptor& descriptor();      // id, name, declared parameters
//     MyMcm(const live::sdk::Host& host, const live_character& character);
//     std::unique_ptr<live::sdk::Task> start(...) override;
//   };
//   LIVE_SDK_PLUGIN(kMyPluginDescriptor, MyMcm)           // the one exported symbol
//
// The layer turns every C call into a virtual call, checks parameter sets against the
// declarations before your code sees them, and stops every exception at the ABI boundary.
// See plugins/pose/ for a complete example. Decision units are classes too (decision.hpp), listed
// in the same LIVE_SDK_PLUGIN, beside MCMs or alone.
#ifndef LIVE_CPP_PLUGIN_HPP
#define LIVE_CPP_PLUGIN_HPP

#include <cstring>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "../live.h"
#include "decision.hpp"
#include "host.hpp"
#include "params.hpp"

namespace live::sdk {

// A checked parameter set: every declared parameter is there, of its declared type and within
// its bounds, so the accessors need no error handling. Valid during the call that gives it.
class Params {
 public:
  Params(const live_mcm_descriptor& descriptor, const live_param_set& set)
      : descriptor_(descriptor), set_(set) {}

  const live_param_value& value(const char* id) const {
    for (uint32_t i = 0; i < set_.count; ++i) {
      if (std::strcmp(set_.values[i].id, id) == 0) return set_.values[i];
    }
    // Asking for an undeclared id is a bug in the plugin, caught by the layer's thunks.
    throw std::logic_error(std::string("no parameter '") + id + "' is declared by " +
                           descriptor_.id);
  }
  double number(const char* id) const { return value(id).number; }
  bool boolean(const char* id) const { return value(id).number != 0.0; }
  std::string text(const char* id) const { return value(id).text; }
  const live_param_set& c_set() const { return set_; }

 private:
  const live_mcm_descriptor& descriptor_;
  const live_param_set& set_;
};

// Where a generator explains a failure; each method returns the status to return.
class Error {
 public:
  explicit Error(live_error* error) : error_(error) {}
  live_status invalid_parameter(const char* param, const std::string& message) const {
    return fail(error_, LIVE_ERROR_INVALID_PARAMETER, param, message);
  }
  live_status failed(const std::string& message) const {
    return fail(error_, LIVE_ERROR_FAILED, nullptr, message);
  }
  live_error* c_error() const { return error_; }

 private:
  live_error* error_;
};

// One running task. Created by Mcm::start(), destroyed when the task ends.
class Task {
 public:
  virtual ~Task() = default;
  // Writes one frame. Real-time: no allocation, no I/O, no locks.
  virtual live_status evaluate(const live_eval_context& context, live_pose_view& pose,
                               Error& error) = 0;
  virtual void standby(const live_eval_context& /*context*/) {}
  virtual void resume(const live_eval_context& /*context*/) {}
  virtual void end(live_end_reason /*reason*/, const live_eval_context& /*context*/) {}
  // True when every successful evaluate() writes all of pose.rotations: the host then skips
  // filling the view with the current pose first (live.mcm.full-pose/1, mcm.h). Asked once,
  // after start().
  virtual bool writes_every_rotation() const { return false; }
};

// One MCM instance for one character. Derive from it and add, in the derived class:
//   static const live_mcm_descriptor& descriptor();
//   YourMcm(const Host& host, const live_character& character);
class Mcm {
 public:
  virtual ~Mcm() = default;
  // Checks beyond the declared bounds (that the clip exists, that keys are in order...). The
  // declared bounds are checked before this is called.
  virtual live_status validate(const live_task_info& /*task*/, const Params& /*params*/,
                               Error& /*error*/) {
    return LIVE_OK;
  }
  // Starts a task whose parameters passed validate(). Returning nullptr with an error set
  // refuses it.
  virtual std::unique_ptr<Task> start(const live_task_info& task, const Params& params,
                                      const live_eval_context& context, Error& error) = 0;
};

namespace detail {

inline live_status internal_error(live_error* error, const char* what) {
  return fail(error, LIVE_ERROR_INTERNAL, nullptr, std::string("exception: ") + what);
}

// The C face of one instance of McmT.
template <class McmT>
struct Instance {
  live_mcm c_mcm;
  std::unique_ptr<McmT> impl;

  static McmT& self(const live_mcm* mcm) { return *static_cast<Instance*>(mcm->mcm_data)->impl; }

  static void destroy(const live_mcm* mcm) { delete static_cast<Instance*>(mcm->mcm_data); }

  static bool writes_every_rotation(const live_mcm*, void* task_data) {
    return task_data != nullptr && static_cast<const Task*>(task_data)->writes_every_rotation();
  }

  static const void* get_extension(const live_mcm*, const char* id) {
    static constexpr live_mcm_full_pose kFullPose{&writes_every_rotation};
    if (id != nullptr && std::strcmp(id, LIVE_MCM_FULL_POSE_ID) == 0) return &kFullPose;
    return nullptr;
  }

  static live_status check(const live_mcm* mcm, const live_task_info* task,
                           const live_param_set* params, live_error* error) {
    if (task == nullptr || (task->bone_count > 0 && task->bones == nullptr)) {
      return fail(error, LIVE_ERROR_INVALID_ARGUMENT, nullptr, "no task was given");
    }
    const live_mcm_descriptor& descriptor = McmT::descriptor();
    const live_status status =
        check_param_set(descriptor.params, descriptor.param_count, params, error);
    if (status != LIVE_OK) return status;
    Error wrapped(error);
    return self(mcm).validate(*task, Params(descriptor, *params), wrapped);
  }

  static live_status validate_task(const live_mcm* mcm, const live_task_info* task,
                                   const live_param_set* params, live_error* error) {
    try {
      return check(mcm, task, params, error);
    } catch (const std::exception& e) {
      return internal_error(error, e.what());
    } catch (...) {
      return internal_error(error, "unknown");
    }
  }

  static live_status start_task(const live_mcm* mcm, const live_task_info* task,
                                const live_param_set* params, const live_eval_context* context,
                                void** task_data, live_error* error) {
    try {
      if (context == nullptr || task_data == nullptr) {
        return fail(error, LIVE_ERROR_INVALID_ARGUMENT, nullptr, "no context or task_data");
      }
      const live_status status = check(mcm, task, params, error);
      if (status != LIVE_OK) return status;
      Error wrapped(error);
      std::unique_ptr<Task> started =
          self(mcm).start(*task, Params(McmT::descriptor(), *params), *context, wrapped);
      if (!started) {
        if (error != nullptr && error->message[0] == '\0') wrapped.failed("the task did not start");
        return LIVE_ERROR_FAILED;
      }
      *task_data = started.release();
      return LIVE_OK;
    } catch (const std::exception& e) {
      return internal_error(error, e.what());
    } catch (...) {
      return internal_error(error, "unknown");
    }
  }

  static live_status evaluate(const live_mcm*, void* task_data, const live_eval_context* context,
                              live_pose_view* pose, live_error* error) {
    try {
      if (task_data == nullptr || context == nullptr || pose == nullptr) {
        return fail(error, LIVE_ERROR_INVALID_ARGUMENT, nullptr, "no task, context or pose");
      }
      Error wrapped(error);
      return static_cast<Task*>(task_data)->evaluate(*context, *pose, wrapped);
    } catch (const std::exception& e) {
      return internal_error(error, e.what());
    } catch (...) {
      return internal_error(error, "unknown");
    }
  }

  static void standby(const live_mcm*, void* task_data, const live_eval_context* context) {
    if (task_data == nullptr || context == nullptr) return;
    try {
      static_cast<Task*>(task_data)->standby(*context);
    } catch (...) {
    }
  }

  static void resume(const live_mcm*, void* task_data, const live_eval_context* context) {
    if (task_data == nullptr || context == nullptr) return;
    try {
      static_cast<Task*>(task_data)->resume(*context);
    } catch (...) {
    }
  }

  static void end_task(const live_mcm*, void* task_data, uint32_t reason,
                       const live_eval_context* context) {
    std::unique_ptr<Task> task(static_cast<Task*>(task_data));
    if (!task || context == nullptr) return;
    try {
      task->end(static_cast<live_end_reason>(reason), *context);
    } catch (...) {
    }
  }

  static const live_mcm* create(const live_host* host, const live_character& character) {
    auto instance = std::make_unique<Instance>();
    instance->impl = std::make_unique<McmT>(Host(host), character);
    instance->c_mcm =
        live_mcm{&McmT::descriptor(), instance.get(), &destroy, &get_extension, &validate_task,
                 &start_task,         &evaluate,      &standby, &resume,        &end_task};
    return &instance.release()->c_mcm;
  }
};

// The factory over a list of MCM classes.
template <class... McmTs>
struct McmFactory {
  static uint32_t count(const live_mcm_factory*) { return sizeof...(McmTs); }

  static const live_mcm_descriptor* get_descriptor(const live_mcm_factory*, uint32_t index) {
    const live_mcm_descriptor* descriptors[] = {&McmTs::descriptor()...};
    return index < sizeof...(McmTs) ? descriptors[index] : nullptr;
  }

  static const live_mcm* create(const live_mcm_factory*, const live_host* host, const char* mcm_id,
                                const live_character* character, live_error* error) {
    if (mcm_id == nullptr || character == nullptr || character->skeleton == nullptr) {
      fail(error, LIVE_ERROR_INVALID_ARGUMENT, nullptr, "no MCM id or character was given");
      return nullptr;
    }
    try {
      const live_mcm* created = nullptr;
      // Tries each class in turn; the first whose id matches is built. (The cast to void tells
      // clang the fold's value is unused on purpose.)
      static_cast<void>(((created == nullptr && std::strcmp(McmTs::descriptor().id, mcm_id) == 0
                              ? (created = Instance<McmTs>::create(host, *character), true)
                              : false) ||
                         ...));
      if (created == nullptr) {
        fail(error, LIVE_ERROR_NOT_FOUND, nullptr,
             std::string("this plugin has no MCM '") + mcm_id + "'");
      }
      return created;
    } catch (const std::exception& e) {
      internal_error(error, e.what());
      return nullptr;
    }
  }

  static constexpr live_mcm_factory factory{&count, &get_descriptor, &create};
};

// The classes of one kind among those LIVE_SDK_PLUGIN lists: Only<Base, TypeList<>, Ts...>::type
// is the TypeList of the Ts derived from Base, in their order.
template <class... Ts>
struct TypeList {};
template <class Base, class Kept, class... Ts>
struct Only {
  using type = Kept;
};
template <class Base, class... Kept, class T, class... Rest>
struct Only<Base, TypeList<Kept...>, T, Rest...>
    : Only<Base,
           std::conditional_t<std::is_base_of_v<Base, T>, TypeList<Kept..., T>, TypeList<Kept...>>,
           Rest...> {};

// A factory over a list of classes, or NULL for an empty list: a plugin offers only the
// factories it has classes for.
template <class List>
struct McmFactoryOf {
  static const void* get() { return nullptr; }
};
template <class M, class... Ms>
struct McmFactoryOf<TypeList<M, Ms...>> {
  static const void* get() { return &McmFactory<M, Ms...>::factory; }
};
template <class List>
struct DecisionFactoryOf {
  static const void* get() { return nullptr; }
};
template <class U, class... Us>
struct DecisionFactoryOf<TypeList<U, Us...>> {
  static const void* get() { return &DecisionFactory<U, Us...>::factory; }
};

// Library state: the factories are offered only between init() and deinit().
template <class... Ts>
struct Entry {
  static_assert(((std::is_base_of_v<Mcm, Ts> || std::is_base_of_v<DecisionUnit, Ts>)&&...),
                "LIVE_SDK_PLUGIN lists MCM classes (derived from live::sdk::Mcm) and decision "
                "unit classes (derived from live::sdk::DecisionUnit)");
  using Mcms = typename Only<Mcm, TypeList<>, Ts...>::type;
  using Units = typename Only<DecisionUnit, TypeList<>, Ts...>::type;

  static bool& initialised() {
    static bool value = false;
    return value;
  }
  static bool init(const char*) {
    initialised() = true;
    return true;
  }
  static void deinit() { initialised() = false; }
  static const void* get_factory(const char* factory_id) {
    if (!initialised() || factory_id == nullptr) return nullptr;
    if (std::strcmp(factory_id, LIVE_MCM_FACTORY_ID) == 0) return McmFactoryOf<Mcms>::get();
    if (std::strcmp(factory_id, LIVE_DECISION_FACTORY_ID) == 0) {
      return DecisionFactoryOf<Units>::get();
    }
    return nullptr;
  }
};

}  // namespace detail

// A descriptor for an MCM class, with the declarations in a static array.
template <uint32_t N>
constexpr live_mcm_descriptor mcm_descriptor(const char* id, const char* name, const char* vendor,
                                             const char* version, const char* description,
                                             const live_param_info (&params)[N]) {
  return live_mcm_descriptor{LIVE_ABI_VERSION_INIT, id, name,  vendor, version,
                             description,           N,  params};
}

// A descriptor for an MCM that takes no parameters.
constexpr live_mcm_descriptor mcm_descriptor(const char* id, const char* name, const char* vendor,
                                             const char* version, const char* description) {
  return live_mcm_descriptor{LIVE_ABI_VERSION_INIT, id, name,   vendor, version,
                             description,           0,  nullptr};
}

}  // namespace live::sdk

// Defines the plugin's entry symbol, offering the listed classes: MCMs (live::sdk::Mcm) through
// the MCM factory, decision units (live::sdk::DecisionUnit, decision.hpp) through the decision
// factory, in any mix. Use once per library.
#define LIVE_SDK_PLUGIN(PLUGIN_DESCRIPTOR, ...)                          \
  LIVE_DEFINE_ENTRY = {LIVE_ABI_VERSION_INIT, &(PLUGIN_DESCRIPTOR),      \
                       &::live::sdk::detail::Entry<__VA_ARGS__>::init,   \
                       &::live::sdk::detail::Entry<__VA_ARGS__>::deinit, \
                       &::live::sdk::detail::Entry<__VA_ARGS__>::get_factory}

#endif  // LIVE_CPP_PLUGIN_HPP
