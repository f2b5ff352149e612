// The validator's checks of decision units (validator.cpp runs them in its child process).
#ifndef LIVE_HOST_VALIDATOR_UNITS_HPP
#define LIVE_HOST_VALIDATOR_UNITS_HPP

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "live/host/validator.hpp"

namespace live::validator {

// Why a check failed, or nothing when it passed.
using Failure = std::optional<std::string>;
// Runs one named check and reports it; returns whether it passed.
using RunCheck = std::function<bool(const std::string& name, const std::function<Failure()>&)>;

// Creates each decision unit of `file` as the host does (after the plugin was deinitialised by
// the checks before: the host's registry initialises it again), gives it an empty and a bad
// script, and known, unknown, empty and 100 KB orders, and checks what it answers against
// decision.h's contract and the MCMs the host loads.
void check_decision_units(const std::filesystem::path& file, const ValidatorSettings& settings,
                          const RunCheck& check);

}  // namespace live::validator

#endif  // LIVE_HOST_VALIDATOR_UNITS_HPP
