#include "live/host/validator.hpp"

#include <live/live.h>
#include <live/cpp/params.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <set>

#define BOOST_DLL_USE_STD_FS
#include <boost/dll/shared_library.hpp>

#include "child_process.hpp"
#include "live/host/plugin_calls.hpp"
#include "live/host/plugins.hpp"
#include "live/host/session.hpp"
#include "validator_units.hpp"

namespace live {

bool ValidationReport::passed() const {
  return abort_reason.empty() && failed_count() == 0 && !checks.empty();
}

size_t ValidationReport::failed_count() const {
  size_t failed = 0;
  for (const ValidationCheck& check : checks)
    failed += check.passed ? 0 : 1;
  return failed;
}

namespace {

// The child writes one line per event to the pipe:
//   "BEGIN <name>", then "PASS <name>" or "FAIL <name>\t<message>".
class Protocol {
 public:
  explicit Protocol(int fd) : fd_(fd) {}
  void line(const std::string& text) const {
    std::string out = text;
    for (char& c : out) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    out += '\n';
    for (size_t done = 0; done < out.size();) {
      const ssize_t n = ::write(fd_, out.data() + done, out.size() - done);
      if (n <= 0) return;
      done += static_cast<size_t>(n);
    }
  }

 private:
  int fd_;
};

using validator::Failure;

// The decision factory's first revision, which the host refuses (plugins.cpp says why).
constexpr const char* kRetiredDecisionFactoryId = "live.decision-factory/1";

std::string error_text(const live_error& error) {
  return error.message[0] != '\0' ? std::string(error.message) : std::string("(no message)");
}

// The checks, run inside the child.
class PluginChecker {
 public:
  PluginChecker(const std::filesystem::path& file, const ValidatorSettings& settings,
                const Protocol& protocol)
      : file_(file), settings_(settings), protocol_(protocol), random_(settings.seed) {}

  void run() {
    if (!check("load", [&] { return load(); })) return;
    if (!check("entry", [&] { return nonempty(check_entry(entry_)); })) return;
    check("init-deinit-twice", [&] { return init_deinit_twice(); });
    if (!check("init", [&] {
          return entry_->init(file_.c_str()) ? Failure() : Failure("init() returned false");
        })) {
      return;
    }
    check("unknown-factory-ids", [&] { return unknown_factories(); });
    mcm_factory_ = static_cast<const live_mcm_factory*>(entry_->get_factory(LIVE_MCM_FACTORY_ID));
    decision_factory_ =
        static_cast<const live_decision_factory*>(entry_->get_factory(LIVE_DECISION_FACTORY_ID));
    check("offers-a-factory", [&]() -> Failure {
      if (mcm_factory_ != nullptr || decision_factory_ != nullptr ||
          entry_->get_factory(LIVE_DEVICE_FACTORY_ID) != nullptr) {
        return Failure();
      }
      std::string why = std::string("get_factory() returns NULL for ") + LIVE_MCM_FACTORY_ID +
                        ", " + LIVE_DECISION_FACTORY_ID + " and " + LIVE_DEVICE_FACTORY_ID;
      if (entry_->get_factory(kRetiredDecisionFactoryId) != nullptr) {
        why += std::string("; it offers ") + kRetiredDecisionFactoryId +
               ", which this host no longer takes: rebuild it against this SDK";
      }
      return why;
    });
    if (mcm_factory_ != nullptr && check("mcm-descriptors", [&] { return mcm_descriptors(); })) {
      check("create-unknown-mcm", [&] { return create_unknown_mcm(); });
      for (const live_mcm_descriptor* descriptor : mcms_)
        check_mcm(*descriptor);
    }
    const bool units_described = decision_factory_ != nullptr && check("decision-descriptors", [&] {
                                   return decision_descriptors();
                                 });
    check("deinit", [&] {
      entry_->deinit();
      return Failure();
    });
    // Units run in the host's own session and registry, which initialise the plugin again.
    if (decision_factory_ != nullptr && units_described) {
      validator::check_decision_units(
          file_, settings_, [&](const std::string& name, const std::function<Failure()>& body) {
            return check(name, body);
          });
    }
  }

 private:
  static Failure nonempty(const std::string& why) { return why.empty() ? Failure() : Failure(why); }

  bool check(const std::string& name, const std::function<Failure()>& body) {
    protocol_.line("BEGIN " + name);
    Failure failure;
    try {
      failure = body();
    } catch (const std::exception& e) {
      failure = std::string("the host caught an exception: ") + e.what();
    }
    if (failure) {
      protocol_.line("FAIL " + name + "\t" + *failure);
      return false;
    }
    protocol_.line("PASS " + name);
    return true;
  }

  Failure load() {
    try {
      library_.load(file_, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
    } catch (const std::exception& e) {
      return "cannot be loaded: " + load_failure(file_, e);
    }
    if (!library_.has(LIVE_PLUGIN_ENTRY_SYMBOL))
      return Failure("it has no live_plugin_entry symbol");
    entry_ = &library_.get<const live_entry>(LIVE_PLUGIN_ENTRY_SYMBOL);
    return Failure();
  }

  Failure init_deinit_twice() {
    for (int round = 1; round <= 2; ++round) {
      if (!entry_->init(file_.c_str())) {
        return "init() returned false on round " + std::to_string(round);
      }
      if (entry_->get_factory(LIVE_MCM_FACTORY_ID) == nullptr &&
          entry_->get_factory(LIVE_DECISION_FACTORY_ID) == nullptr &&
          entry_->get_factory(LIVE_DEVICE_FACTORY_ID) == nullptr) {
        return "after init() on round " + std::to_string(round) + " no factory is offered";
      }
      entry_->deinit();
    }
    return Failure();
  }

  Failure unknown_factories() {
    for (const char* id :
         {"live.no-such-factory/1", "", "live.mcm-factory/999", "live.mcm-factory"}) {
      if (entry_->get_factory(id) != nullptr) {
        return std::string("get_factory(\"") + id + "\") should return NULL";
      }
    }
    return Failure();
  }

  Failure mcm_descriptors() {
    const live_mcm_factory* f = mcm_factory_;
    if (f->count == nullptr || f->get_descriptor == nullptr || f->create == nullptr) {
      return Failure("the MCM factory lacks count, get_descriptor or create");
    }
    const uint32_t count = f->count(f);
    if (count == 0) return Failure("the MCM factory offers no MCM");
    std::set<std::string> ids;
    for (uint32_t i = 0; i < count; ++i) {
      const live_mcm_descriptor* descriptor = f->get_descriptor(f, i);
      if (std::string why = check_mcm_descriptor(descriptor); !why.empty()) return why;
      if (!ids.insert(descriptor->id).second) {
        return std::string("MCM id '") + descriptor->id + "' is offered twice";
      }
      if (f->get_descriptor(f, i) != descriptor) {
        return "get_descriptor(" + std::to_string(i) + ") returns a different pointer each call";
      }
      mcms_.push_back(descriptor);
    }
    if (f->get_descriptor(f, count) != nullptr) {
      return "get_descriptor(count) should return NULL";
    }
    if (f->get_descriptor(f, std::numeric_limits<uint32_t>::max()) != nullptr) {
      return Failure("get_descriptor(UINT32_MAX) should return NULL");
    }
    return Failure();
  }

  Failure create_unknown_mcm() {
    live_error error{};
    const live_mcm* mcm =
        mcm_factory_->create(mcm_factory_, session_.host(), "no-such-mcm", &character(), &error);
    if (mcm != nullptr) {
      mcm->destroy(mcm);
      return Failure("create(\"no-such-mcm\") should return NULL");
    }
    if (error.message[0] == '\0') return Failure("create(\"no-such-mcm\") gave no message");
    return Failure();
  }

  Failure decision_descriptors() {
    const live_decision_factory* f = decision_factory_;
    if (f->count == nullptr || f->get_descriptor == nullptr || f->create == nullptr) {
      return Failure("the decision factory lacks count, get_descriptor or create");
    }
    std::set<std::string> ids;
    const uint32_t count = f->count(f);
    if (count == 0) return Failure("the decision factory offers no unit");
    for (uint32_t i = 0; i < count; ++i) {
      const live_decision_descriptor* d = f->get_descriptor(f, i);
      if (std::string why = check_decision_descriptor(d); !why.empty()) return why;
      if (!ids.insert(d->id).second)
        return std::string("decision id '") + d->id + "' is offered twice";
    }
    if (f->get_descriptor(f, count) != nullptr)
      return Failure("get_descriptor(count) should return NULL");
    live_error error{};
    if (const live_decision_unit* unit = f->create(f, session_.host(), "no-such-unit", &error)) {
      unit->destroy(unit);
      return Failure("create(\"no-such-unit\") should return NULL");
    }
    if (error.message[0] == '\0') return Failure("create(\"no-such-unit\") gave no message");
    return Failure();
  }

  const live_character& character() {
    const SceneCharacter& c = session_.scene().characters[0];
    character_ =
        live_character{0, c.name.c_str(), &c.skeleton->c_view(), to_live(c.rest_root_translation)};
    return character_;
  }

  uint32_t bone_count() const { return session_.scene().characters[0].skeleton->bone_count(); }

  // A task over `bones` with a finite end, so that every weight and parameter makes sense.
  live_task_info task(const std::vector<uint32_t>& bones) const {
    return live_task_info{"validator-task",
                          static_cast<uint32_t>(bones.size()),
                          bones.empty() ? nullptr : bones.data(),
                          0.0,
                          10.0,
                          LIVE_PRIORITY_LOW,
                          0.0,
                          0.0};
  }

  static live_eval_context context(uint32_t frame, uint32_t frames) {
    live_eval_context c{};
    c.frame = frame;
    c.dt = 1.0 / 30.0;
    c.time = frame * c.dt;
    c.task_time = c.time;
    c.u = frames > 1 ? static_cast<double>(frame) / (frames - 1) : 0.0;
    return c;
  }

  // Starts a task, evaluates it for `frames` frames (with a standby and resume halfway), checks
  // every output, and ends it.
  Failure run_task(const live_mcm* mcm, const std::vector<uint32_t>& bones, const ParamSet& params,
                   uint32_t frames, bool refusal_allowed) {
    const live_task_info info = task(bones);
    const live_param_set& set = params.c_set();
    live_eval_context ctx = context(0, frames);
    live_error error{};
    void* task_data = nullptr;
    const live_status started = mcm->start_task(mcm, &info, &set, &ctx, &task_data, &error);
    if (started != LIVE_OK) {
      if (refusal_allowed && error.message[0] != '\0') return Failure();
      return "start_task refused (" + error_text(error) + ")";
    }
    std::vector<live_quat> rotations(bones.size());
    const bool drives_root = !bones.empty() && bones[0] == 0;
    // A task that declares it writes every rotation (live.mcm.full-pose/1) gets a view full of
    // NaN, as a host that believes it may give: a bone it leaves alone fails the check below.
    const bool claims_every_rotation = writes_every_rotation(mcm, task_data);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const live_quat unwritten =
        claims_every_rotation ? live_quat{nan, nan, nan, nan} : live_quat{0, 0, 0, 1};
    Failure failure;
    for (uint32_t frame = 0; frame < frames && !failure; ++frame) {
      ctx = context(frame, frames);
      if (frame == frames / 2) {
        mcm->standby(mcm, task_data, &ctx);
        mcm->resume(mcm, task_data, &ctx);
      }
      std::fill(rotations.begin(), rotations.end(), unwritten);
      live_vec3 root{0.0f, 0.95f, 0.0f};
      live_pose_view view{
          static_cast<uint32_t>(bones.size()), bones.empty() ? nullptr : bones.data(),
          rotations.empty() ? nullptr : rotations.data(), drives_root ? &root : nullptr};
      error = live_error{};
      if (mcm->evaluate(mcm, task_data, &ctx, &view, &error) != LIVE_OK) {
        failure =
            "evaluate failed at frame " + std::to_string(frame) + " (" + error_text(error) + ")";
        break;
      }
      for (size_t k = 0; k < rotations.size(); ++k) {
        const live_quat& q = rotations[k];
        const float norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
        if (!std::isfinite(norm) || std::fabs(norm - 1.0f) > 1e-3f) {
          failure =
              "frame " + std::to_string(frame) + ", bone " + std::to_string(bones[k]) +
              ": the rotation is not a finite unit quaternion (|q| = " + sdk::format_number(norm) +
              ")";
          if (claims_every_rotation) {
            *failure +=
                "; the task declares live.mcm.full-pose/1, so the host does not fill its "
                "view: it must write every rotation";
          }
          break;
        }
      }
      if (!std::isfinite(root.x) || !std::isfinite(root.y) || !std::isfinite(root.z)) {
        failure = "frame " + std::to_string(frame) + ": the root translation is not finite";
      }
    }
    mcm->end_task(mcm, task_data, failure ? LIVE_END_FAILED : LIVE_END_REACHED, &ctx);
    return failure;
  }

  // Expects validate_task and start_task both to refuse `params`, naming `param`.
  Failure expect_refusal(const live_mcm* mcm, const ParamSet& params, const char* param,
                         const std::string& what) {
    std::vector<uint32_t> bones{0};
    const live_task_info info = task(bones);
    const live_param_set& set = params.c_set();
    live_error error{};
    const live_status validated = mcm->validate_task(mcm, &info, &set, &error);
    if (validated == LIVE_OK) return what + " was accepted by validate_task";
    if (validated != LIVE_ERROR_INVALID_PARAMETER && validated != LIVE_ERROR_INVALID_ARGUMENT) {
      return what + ": validate_task returned status " + std::to_string(validated) +
             " instead of LIVE_ERROR_INVALID_PARAMETER";
    }
    if (error.message[0] == '\0') return what + ": refused without a message";
    if (param != nullptr && std::strcmp(error.param, param) != 0) {
      return what + ": refused, but live_error.param is '" + error.param + "' instead of '" +
             param + "'";
    }
    live_eval_context ctx = context(0, 1);
    void* task_data = nullptr;
    error = live_error{};
    if (mcm->start_task(mcm, &info, &set, &ctx, &task_data, &error) == LIVE_OK) {
      mcm->end_task(mcm, task_data, LIVE_END_FAILED, &ctx);
      return what + " was accepted by start_task";
    }
    return Failure();
  }

  Failure expect_accepted(const live_mcm* mcm, const ParamSet& params, const std::string& what) {
    std::vector<uint32_t> bones{1, 2};
    const live_task_info info = task(bones);
    const live_param_set& set = params.c_set();
    live_error error{};
    if (mcm->validate_task(mcm, &info, &set, &error) != LIVE_OK) {
      return what + " was refused (" + error_text(error) + ")";
    }
    if (Failure f = run_task(mcm, bones, params, 3, false)) return what + ": " + *f;
    return Failure();
  }

  bool has_required(const live_mcm_descriptor& descriptor) const {
    for (uint32_t i = 0; i < descriptor.param_count; ++i) {
      if (descriptor.params[i].flags & LIVE_PARAM_FLAG_REQUIRED) return true;
    }
    return false;
  }

  void check_mcm(const live_mcm_descriptor& descriptor) {
    const std::string id = descriptor.id;
    const live_mcm* mcm = nullptr;
    if (!check(id + ": create-destroy", [&] { return create_destroy(descriptor, mcm); })) return;
    check(id + ": unknown-extension", [&] {
      return mcm->get_extension(mcm, "live.no-such-extension/1") == nullptr
                 ? Failure()
                 : Failure("get_extension of an unknown id should return NULL");
    });
    const ParamSet defaults = ParamSet::defaults(descriptor);
    const bool required = has_required(descriptor);
    std::vector<uint32_t> all(bone_count());
    for (uint32_t b = 0; b < all.size(); ++b)
      all[b] = b;
    check(id + ": defaults", [&]() -> Failure {
      std::vector<uint32_t> bones = all;
      const live_task_info info = task(bones);
      const live_param_set& set = defaults.c_set();
      live_error error{};
      const live_status status = mcm->validate_task(mcm, &info, &set, &error);
      if (required) {
        // Without the required values the defaults must be refused, cleanly.
        return status != LIVE_OK && error.message[0] != '\0'
                   ? Failure()
                   : Failure("a set missing required parameters was not refused with a message");
      }
      if (status != LIVE_OK) return "the declared defaults are refused (" + error_text(error) + ")";
      return run_task(mcm, bones, defaults, settings_.frames, false);
    });
    if (required) {
      check(id + ": required-examples", [&]() -> Failure {
        std::optional<ParamSet> example = examples(descriptor, false);
        if (!example) {
          return Failure(
              "a required parameter has no hint (clip, object, bone) the validator could fill, so "
              "evaluate() cannot be exercised; declare one");
        }
        std::vector<uint32_t> bones = all;
        const live_task_info info = task(bones);
        live_error error{};
        if (mcm->validate_task(mcm, &info, &example->c_set(), &error) != LIVE_OK) {
          example = examples(descriptor, true);
          error = live_error{};
          if (mcm->validate_task(mcm, &info, &example->c_set(), &error) != LIVE_OK) {
            return "a set with the required parameters (and the optional clips and objects) "
                   "filled from the scene (" +
                   describe(descriptor, *example) + ") is refused (" + error_text(error) + ")";
          }
        }
        return run_task(mcm, bones, *example, settings_.frames, false);
      });
    }
    if (!required) {
      check(id + ": zero-bones",
            [&] { return run_task(mcm, {}, defaults, settings_.frames, true); });
      check(id + ": random-bone-subsets", [&]() -> Failure {
        for (uint32_t round = 0; round < settings_.random_subsets; ++round) {
          std::vector<uint32_t> bones;
          for (uint32_t b = 0; b < bone_count(); ++b) {
            if (std::bernoulli_distribution(0.4)(random_)) bones.push_back(b);
          }
          if (Failure f = run_task(mcm, bones, defaults, settings_.frames, true)) {
            return "subset " + std::to_string(round) + " (" + std::to_string(bones.size()) +
                   " bones): " + *f;
          }
        }
        return Failure();
      });
      check(id + ": end-without-evaluate", [&]() -> Failure {
        std::vector<uint32_t> bones{0, 1};
        const live_task_info info = task(bones);
        const live_param_set& set = defaults.c_set();
        live_eval_context ctx = context(0, 1);
        for (int round = 0; round < 2; ++round) {
          live_error error{};
          void* data = nullptr;
          if (mcm->start_task(mcm, &info, &set, &ctx, &data, &error) != LIVE_OK) {
            return "start_task refused (" + error_text(error) + ")";
          }
          if (round == 1) mcm->standby(mcm, data, &ctx);
          mcm->end_task(mcm, data, LIVE_END_KILLED, &ctx);
        }
        return Failure();
      });
    }
    for (uint32_t i = 0; i < descriptor.param_count; ++i) {
      const live_param_info& info = descriptor.params[i];
      check(id + ": parameter " + info.id,
            [&] { return check_param(mcm, descriptor, info, required); });
    }
    check(id + ": malformed-sets", [&] { return malformed_sets(mcm, descriptor, defaults); });
    mcm->destroy(mcm);
  }

  Failure create_destroy(const live_mcm_descriptor& descriptor, const live_mcm*& kept) {
    for (int round = 0; round < 2; ++round) {
      live_error error{};
      const live_mcm* mcm =
          mcm_factory_->create(mcm_factory_, session_.host(), descriptor.id, &character(), &error);
      if (mcm == nullptr) return "create returned NULL (" + error_text(error) + ")";
      if (mcm->descriptor != &descriptor &&
          (mcm->descriptor == nullptr || std::strcmp(mcm->descriptor->id, descriptor.id) != 0)) {
        mcm->destroy(mcm);
        return Failure("the instance's descriptor is not the factory's");
      }
      if (!mcm->destroy || !mcm->get_extension || !mcm->validate_task || !mcm->start_task ||
          !mcm->evaluate || !mcm->standby || !mcm->resume || !mcm->end_task) {
        return Failure("the instance lacks one of its functions");
      }
      if (round == 0) {
        mcm->destroy(mcm);
      } else {
        kept = mcm;
      }
    }
    return Failure();
  }

  // A set where one value is changed by `change`.
  static ParamSet with(const ParamSet& base, const char* id,
                       const std::function<void(ParamSet::Value&)>& change) {
    ParamSet set = base;
    change(*set.find(id));
    return set;
  }

  // A complete set for the declared parameters: defaults, and for required ones a value of the
  // right type (a minimum, the first choice).
  static ParamSet complete(const live_mcm_descriptor& descriptor) {
    ParamSet set = ParamSet::defaults(descriptor);
    for (uint32_t i = 0; i < descriptor.param_count; ++i) {
      const live_param_info& info = descriptor.params[i];
      if (!(info.flags & LIVE_PARAM_FLAG_REQUIRED)) continue;
      ParamSet::Value& v = *set.find(info.id);
      v.number = info.min_value;
      if (info.type == LIVE_PARAM_CHOICE && info.choice_count > 0) v.text = info.choices[0];
    }
    return set;
  }

  // For an MCM with required parameters, a set it should accept on the validator's scene, so
  // that its evaluate() is exercised too: the defaults, and for each required parameter a value
  // of what its hint says it names: the character's first clip, the scene's first object, and
  // for bones the line of three bones ending at the deepest one (a chain for IK). Empty when a
  // required parameter has no hint to go by.
  // With `optional_too`, the optional clip and object parameters are filled as well, for an MCM
  // that needs one of several (IK: goal, goal_object or path).
  std::optional<ParamSet> examples(const live_mcm_descriptor& descriptor, bool optional_too) {
    ParamSet set = complete(descriptor);
    const SceneCharacter& c = session_.scene().characters[0];
    const Skeleton& skeleton = *c.skeleton;
    const std::span<const int32_t> parents = skeleton.parents();
    uint32_t deepest = 0, deepest_depth = 0;
    for (uint32_t b = 0; b < skeleton.bone_count(); ++b) {
      uint32_t depth = 0;
      for (int32_t p = parents[b]; p >= 0; p = parents[p])
        ++depth;
      if (depth > deepest_depth) deepest = b, deepest_depth = depth;
    }
    std::vector<std::string> line;
    for (int32_t b = static_cast<int32_t>(deepest); b >= 0 && line.size() < 3; b = parents[b])
      line.insert(line.begin(), skeleton.bone_name(static_cast<uint32_t>(b)));
    for (uint32_t i = 0; i < descriptor.param_count; ++i) {
      const live_param_info& info = descriptor.params[i];
      const bool required = (info.flags & LIVE_PARAM_FLAG_REQUIRED) != 0;
      const bool named_thing =
          info.hint == LIVE_PARAM_HINT_CLIP || info.hint == LIVE_PARAM_HINT_OBJECT;
      if (!required && !(optional_too && named_thing)) continue;
      ParamSet::Value& v = *set.find(info.id);
      const bool list = info.type == LIVE_PARAM_STRING_LIST;
      if (info.type != LIVE_PARAM_STRING && !list) continue;  // complete() gave a value
      std::vector<std::string> values;
      if (info.hint == LIVE_PARAM_HINT_CLIP && c.character->library.size() > 0) {
        values = {c.character->library.at(0).name};
      } else if (info.hint == LIVE_PARAM_HINT_OBJECT && !session_.scene().objects.empty()) {
        values = {session_.scene().objects.front().name};
      } else if (info.hint == LIVE_PARAM_HINT_BONE) {
        values = list ? line : std::vector<std::string>{line.back()};
      } else if (required) {
        return std::nullopt;
      } else {
        continue;
      }
      if (list) {
        v.texts = values;
      } else {
        v.text = values.front();
      }
    }
    return set;
  }

  // The required values of `set`, for a message: chain = [Spine, Chest, Neck], clip = "walk".
  static std::string describe(const live_mcm_descriptor& descriptor, const ParamSet& set) {
    std::string text;
    for (uint32_t i = 0; i < descriptor.param_count; ++i) {
      const live_param_info& info = descriptor.params[i];
      if (!(info.flags & LIVE_PARAM_FLAG_REQUIRED)) continue;
      const ParamSet::Value& v = *set.find(info.id);
      if (!text.empty()) text += ", ";
      text += info.id;
      text += " = ";
      if (info.type == LIVE_PARAM_STRING_LIST) {
        text += "[";
        for (size_t k = 0; k < v.texts.size(); ++k) {
          if (k > 0) text += ", ";
          text += v.texts[k];
        }
        text += "]";
      } else if (info.type == LIVE_PARAM_STRING || info.type == LIVE_PARAM_CHOICE) {
        text += "\"";
        text += v.text;
        text += "\"";
      } else {
        text += sdk::format_number(v.number);
      }
    }
    return text;
  }

  Failure check_param(const live_mcm* mcm, const live_mcm_descriptor& descriptor,
                      const live_param_info& info, bool required) {
    const ParamSet base = complete(descriptor);
    const std::string name = std::string("'") + info.id + "'";
    const double span = std::max(1.0, std::fabs(info.max_value - info.min_value));
    // Out of bounds and ill-typed values must be refused, naming the parameter.
    if (Failure f = expect_refusal(mcm,
                                   with(base, info.id,
                                        [&](ParamSet::Value& v) {
                                          v.type = info.type == LIVE_PARAM_BOOL ? LIVE_PARAM_STRING
                                                                                : LIVE_PARAM_BOOL;
                                        }),
                                   info.id, "a value of the wrong type for " + name)) {
      return f;
    }
    switch (info.type) {
      case LIVE_PARAM_BOOL:
        if (Failure f =
                expect_refusal(mcm, with(base, info.id, [](ParamSet::Value& v) { v.number = 2; }),
                               info.id, "the boolean 2 for " + name)) {
          return f;
        }
        break;
      case LIVE_PARAM_INT:
      case LIVE_PARAM_FLOAT: {
        for (double bad :
             {info.min_value - 0.5 * span, info.max_value + 0.5 * span,
              std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
          if (Failure f = expect_refusal(
                  mcm, with(base, info.id, [&](ParamSet::Value& v) { v.number = bad; }), info.id,
                  sdk::format_number(bad) + " for " + name)) {
            return f;
          }
        }
        if (!required) {
          for (double good : {info.min_value, info.max_value}) {
            if (Failure f = expect_accepted(
                    mcm, with(base, info.id, [&](ParamSet::Value& v) { v.number = good; }),
                    "the bound " + sdk::format_number(good) + " for " + name)) {
              return f;
            }
          }
        }
        break;
      }
      case LIVE_PARAM_CHOICE: {
        if (Failure f = expect_refusal(
                mcm, with(base, info.id, [](ParamSet::Value& v) { v.text = "no-such-choice"; }),
                info.id, "an unknown choice for " + name)) {
          return f;
        }
        if (!required) {
          for (uint32_t c = 0; c < info.choice_count; ++c) {
            const std::string choice = info.choices[c];
            if (Failure f = expect_accepted(
                    mcm, with(base, info.id, [&](ParamSet::Value& v) { v.text = choice; }),
                    "the choice '" + choice + "' for " + name)) {
              return f;
            }
          }
        }
        break;
      }
      case LIVE_PARAM_FLOAT_ARRAY: {
        const uint32_t tuple = info.tuple_size == 0 ? 1 : info.tuple_size;
        if (info.max_count < 1000000) {
          if (Failure f = expect_refusal(
                  mcm,
                  with(base, info.id,
                       [&](ParamSet::Value& v) {
                         v.numbers.assign(static_cast<size_t>(info.max_count + 1) * tuple,
                                          info.min_value);
                       }),
                  info.id, "one element more than the maximum for " + name)) {
            return f;
          }
        }
        if (tuple > 1) {
          if (Failure f = expect_refusal(
                  mcm,
                  with(base, info.id,
                       [&](ParamSet::Value& v) { v.numbers.assign(tuple + 1, info.min_value); }),
                  info.id,
                  "a count that is not a multiple of " + std::to_string(tuple) + " for " + name)) {
            return f;
          }
        }
        const size_t count = std::max<size_t>(info.min_count, 1) * tuple;
        for (double bad : {info.min_value - 0.5 * span, info.max_value + 0.5 * span,
                           std::numeric_limits<double>::quiet_NaN()}) {
          if (Failure f = expect_refusal(
                  mcm,
                  with(base, info.id,
                       [&](ParamSet::Value& v) {
                         v.numbers.assign(count, info.min_value);
                         v.numbers[0] = bad;
                       }),
                  info.id, "the element " + sdk::format_number(bad) + " for " + name)) {
            return f;
          }
        }
        // The declared default with every number moved to a bound is within bounds.
        if (!required && info.default_number_count > 0) {
          for (double good : {info.min_value, info.max_value}) {
            if (Failure f = expect_accepted(
                    mcm,
                    with(base, info.id,
                         [&](ParamSet::Value& v) {
                           std::fill(v.numbers.begin(), v.numbers.end(), good);
                         }),
                    "the default of " + name + " at the bound " + sdk::format_number(good))) {
              return f;
            }
          }
        }
        break;
      }
      case LIVE_PARAM_STRING_LIST:
        if (info.max_count < 1000000) {
          if (Failure f = expect_refusal(
                  mcm,
                  with(base, info.id,
                       [&](ParamSet::Value& v) { v.texts.assign(info.max_count + 1, "x"); }),
                  info.id, "one entry more than the maximum for " + name)) {
            return f;
          }
        }
        break;
      default:
        break;
    }
    return Failure();
  }

  Failure malformed_sets(const live_mcm* mcm, const live_mcm_descriptor& descriptor,
                         const ParamSet& defaults) {
    std::vector<uint32_t> bones{0};
    const live_task_info info = task(bones);
    live_error error{};
    if (descriptor.param_count > 0) {
      ParamSet missing = defaults;
      missing.values().pop_back();
      const live_param_set& set = missing.c_set();
      if (mcm->validate_task(mcm, &info, &set, &error) == LIVE_OK) {
        return Failure("a set missing its last value was accepted");
      }
      error = live_error{};
      const live_param_set null_values{descriptor.param_count, nullptr};
      if (mcm->validate_task(mcm, &info, &null_values, &error) == LIVE_OK) {
        return Failure("a set with a count but no values was accepted");
      }
    }
    error = live_error{};
    if (mcm->validate_task(mcm, &info, nullptr, &error) == LIVE_OK) {
      return Failure("a NULL parameter set was accepted");
    }
    return Failure();
  }

  std::filesystem::path file_;
  ValidatorSettings settings_;
  const Protocol& protocol_;
  std::mt19937 random_;
  boost::dll::shared_library library_;
  const live_entry* entry_ = nullptr;
  const live_mcm_factory* mcm_factory_ = nullptr;
  const live_decision_factory* decision_factory_ = nullptr;
  std::vector<const live_mcm_descriptor*> mcms_;
  PluginRegistry no_plugins_;
  Session session_{default_scene(), no_plugins_, SessionSettings{}};
  live_character character_{};
};

}  // namespace

ValidationReport validate_plugin(const std::filesystem::path& file,
                                 const ValidatorSettings& settings) {
  ValidationReport report;
  report.file = file;
  std::string current;  // the check that began and has not finished
  const ChildOutcome outcome = run_in_child(
      [&](int fd) {
        Protocol protocol(fd);
        PluginChecker(file, settings, protocol).run();
      },
      settings.timeout_seconds,
      [&](const std::string& line) {
        if (line.rfind("BEGIN ", 0) == 0) {
          current = line.substr(6);
        } else if (line.rfind("PASS ", 0) == 0) {
          report.checks.push_back({line.substr(5), true, ""});
          current.clear();
        } else if (line.rfind("FAIL ", 0) == 0) {
          const size_t tab = line.find('\t');
          report.checks.push_back({line.substr(5, tab - 5), false,
                                   tab == std::string::npos ? "" : line.substr(tab + 1)});
          current.clear();
        }
      });
  if (!outcome.error.empty()) {
    report.abort_reason = outcome.error;
    return report;
  }
  const bool timed_out = outcome.timed_out;
  const int status = outcome.status;
  const std::string during = current.empty() ? "" : " during the check '" + current + "'";
  if (timed_out) {
    report.abort_reason = "the plugin did not finish within " +
                          sdk::format_number(settings.timeout_seconds) + " s" + during;
  } else if (WIFSIGNALED(status)) {
    report.abort_reason =
        std::string("the plugin crashed with ") + signal_name(WTERMSIG(status)) + during;
  } else if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    report.abort_reason = "the plugin ended the process with exit code " +
                          std::to_string(WEXITSTATUS(status)) + during;
  } else if (!current.empty()) {
    report.abort_reason = "the check '" + current + "' did not finish";
  }
  // The check the child was in when it died failed, whatever the others said.
  if (!current.empty()) report.checks.push_back({current, false, report.abort_reason});
  return report;
}

}  // namespace live
