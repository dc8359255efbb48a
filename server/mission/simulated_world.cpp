#include "server/mission/simulated_world.hpp"

#include <algorithm>
#include <cmath>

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
    options.seed = static_cast<std::uint32_t>(seed ^ (seed >> 32));
    return options;
}

constexpr double kQuietSnrDb = 30;  // a room without a noise fault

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

std::string SimulatedWorld::waypoint_of(const nlohmann::json& args, const std::string& field) const {
    if (args.contains("waypoint") && args["waypoint"].is_string()) {
        const std::string wp = args["waypoint"].get<std::string>();
        try {
            spec().waypoint(wp);
        } catch (const std::out_of_range&) {
            throw SpecError(field + ".waypoint", "world " + spec().name + " has no waypoint " + wp);
        }
        return wp;
    }
    if (args.contains("room") && args["room"].is_string()) {
        const std::string room = args["room"].get<std::string>();
        for (const sim::RoomSpec& r : spec().rooms)
            if (r.name == room) return r.waypoint;
        throw SpecError(field + ".room", "world " + spec().name + " has no room " + room);
    }
    throw SpecError(field + ".waypoint", "a noise fault names a waypoint or a room");
}

void SimulatedWorld::inject(const FaultSpec& fault, const std::string& field) {
    const double at = std::max(fault.at, simulation_.time());
    if (fault.type == "noise") {
        const nlohmann::json& snr = fault.args.contains("snr_db") ? fault.args["snr_db"] : nlohmann::json();
        if (!snr.is_number() || !std::isfinite(snr.get<double>()))
            throw SpecError(field + ".snr_db", "must be a number of dB (speech over noise)");
        scheduled_noise_.push_back({fault.id, waypoint_of(fault.args, field), at, snr.get<double>()});
        return;
    }
    if (fault.type == "clear") {
        const std::string target = fault.args.value("fault", fault.args.value("target", std::string()));
        auto is_target = [&](const Noise& n) { return n.id == target; };
        auto in_force = std::find_if(noise_.begin(), noise_.end(), [&](const auto& kv) { return is_target(kv.second); });
        auto scheduled = std::find_if(scheduled_noise_.begin(), scheduled_noise_.end(), is_target);
        if (in_force != noise_.end() || scheduled != scheduled_noise_.end()) {
            const std::string wp = in_force != noise_.end() ? in_force->first : scheduled->waypoint;
            scheduled_noise_.push_back({fault.id, wp, at, kQuietSnrDb});
            return;
        }
    }
    nlohmann::json j = fault.args;
    j["id"] = fault.id;
    j["type"] = fault.type;
    j["at"] = at;
    try {
        simulation_.inject(sim::parse_fault(j, field));
    } catch (const std::exception& e) {
        throw SpecError(field, e.what());
    }
}

std::vector<std::string> SimulatedWorld::apply_due_noise(double now) {
    std::vector<std::string> applied;
    std::stable_sort(scheduled_noise_.begin(), scheduled_noise_.end(),
                     [](const Noise& a, const Noise& b) { return a.at < b.at; });
    while (!scheduled_noise_.empty() && scheduled_noise_.front().at <= now) {
        const Noise n = scheduled_noise_.front();
        scheduled_noise_.erase(scheduled_noise_.begin());
        noise_[n.waypoint] = n;
        applied.push_back(n.id);
    }
    return applied;
}

double SimulatedWorld::next_noise_change() const {
    double next = kNever;
    for (const Noise& n : scheduled_noise_) next = std::min(next, n.at);
    return next;
}

double SimulatedWorld::snr_db_at(const std::string& waypoint) const {
    auto it = noise_.find(waypoint);
    return it == noise_.end() ? kQuietSnrDb : it->second.snr_db;
}

speech::SpeechChannel& SimulatedWorld::speech(const std::string& pattern) {
    auto& channel = channels_[pattern];
    if (!channel) channel = std::make_unique<speech::SpeechChannel>(speech::MessageTemplate(pattern, {}));
    return *channel;
}

}  // namespace plansim::mission
