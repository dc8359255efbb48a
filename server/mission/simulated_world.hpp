// A mission's physical world: sim/'s Simulation (ODE, OMPL navigation, the
// pose sensor, world faults) kept in step with the mission's clock, the rooms'
// noise that `noise` faults set, and the speech channel of the speak
// controller. The loop owns it; the controllers act through it.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/mission/mission_spec.hpp"
#include "sim/simulation.hpp"
#include "sim/speech/speech_channel.hpp"

namespace plansim::mission {

class SimulatedWorld {
public:
    // Throws WorldError when the world file or its meshes cannot be used.
    SimulatedWorld(const std::filesystem::path& world_file, std::uint64_t seed);

    sim::Simulation& simulation() { return simulation_; }
    const sim::WorldSpec& spec() const { return world_->spec(); }
    // Steps the physics until its time reaches `t` (the mission clock's).
    void advance_to(double t);
    // The period at which a driving robot is looked at: the navigation's control period.
    double control_period() const;

    // A mission fault, now or at fault.at: noise and its clearing are the
    // rooms'; every other type goes to the simulation. Throws SpecError
    // naming `field` for a fault that names nothing here.
    void inject(const FaultSpec& fault, const std::string& field);
    // Noise faults whose time has come; returns their ids.
    std::vector<std::string> apply_due_noise(double now);
    double next_noise_change() const;
    double snr_db_at(const std::string& waypoint) const;

    // The speech channel for `pattern`, made on first use (pocketsphinx loads its model once).
    speech::SpeechChannel& speech(const std::string& pattern);

private:
    struct Noise {
        std::string id, waypoint;
        double at = 0, snr_db = 30;
    };
    std::string waypoint_of(const nlohmann::json& args, const std::string& field) const;

    std::shared_ptr<const sim::World> world_;
    sim::Simulation simulation_;
    std::vector<Noise> scheduled_noise_;
    std::map<std::string, Noise> noise_;  // by waypoint, in force
    std::map<std::string, std::unique_ptr<speech::SpeechChannel>> channels_;
};

}  // namespace plansim::mission
