#include "server/mission/simulated_world.hpp"

#include <algorithm>

#include "server/mission/action_controller.hpp"
#include "server/mission/world.hpp"

namespace plansim::mission {
namespace {

std::shared_ptr<const sim::World> load(const std::filesystem::path& world_file) {
    try {
        return sim::World::load(world_file);
    } catch (const std::exception& e) {
        throw WorldError(e.what());
    }
}

sim::SimulationOptions options_for(std::uint64_t seed) {
    sim::SimulationOptions options;
    options.seed = seed;
    return options;
}

}  // namespace

SimulatedWorld::SimulatedWorld(const std::filesystem::path& world_file, std::uint64_t seed)
    : world_(load(world_file)), simulation_(world_, options_for(seed)) {}

void SimulatedWorld::advance_to(double t) {
    // Half a step of slack: the simulation's time is a whole number of steps.
    while (simulation_.time() + simulation_.step_size() / 2 < t) simulation_.step();
}

double SimulatedWorld::control_period() const {
    return simulation_.step_size() * sim::SimulationOptions{}.control_every;
}

void SimulatedWorld::inject(const sim::FaultSpec& fault, const std::string& where) {
    sim::FaultSpec at_now = fault;
    at_now.at = std::max(fault.at.value_or(0), simulation_.time());
    try {
        simulation_.inject(std::move(at_now), where);
    } catch (const sim::FieldError& e) {
        throw SpecError(e);
    }
}

speech::SpeechChannel& SimulatedWorld::speech(const std::string& pattern) {
    auto& channel = channels_[pattern];
    if (!channel) channel = std::make_unique<speech::SpeechChannel>(speech::MessageTemplate(pattern, {}));
    return *channel;
}

}  // namespace plansim::mission
