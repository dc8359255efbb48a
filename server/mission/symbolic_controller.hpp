// The controller for an operator with no physical meaning, so that any PDDL
// domain can be executed: the action takes its planned duration on the sim
// clock, stretched or shrunk by a seeded spread, and fails with a seeded
// probability. Its effects are the action interface's to apply.
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

#include "server/mission/action_controller.hpp"

namespace plansim::mission {

struct SymbolicOptions {
    double duration_spread = 0;      // actual = planned * (1 + spread * u), u uniform in [-1, 1]
    double failure_probability = 0;  // per action
};

// Reads {"duration_spread": 0.1, "failure_probability": 0.05}; throws
// std::invalid_argument naming `field` and the option on a bad value.
SymbolicOptions parse_symbolic_options(const nlohmann::json& options, const std::string& field);

class SymbolicController : public ActionController {
public:
    SymbolicController(SymbolicOptions options, std::uint64_t seed) : options_(options), seed_(seed) {}
    std::unique_ptr<ActionExecution> execute(const ActionRequest& request) override;

private:
    SymbolicOptions options_;
    std::uint64_t seed_;
};

}  // namespace plansim::mission
