// A mission's physical world: sim/'s Simulation (ODE, OMPL navigation, the
// pose sensor, faults, the rooms' noise) kept in step with the mission's
// clock, and the speech channel of the speak controller. The loop owns it;
// the controllers act through it.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "server/mission/mission_spec.hpp"
#include "sim/simulation.hpp"
#include "sim/speech/speech_channel.hpp"

namespace plansim::mission {

class SimulatedWorld {
public:
    // Throws WorldError when the world file or its meshes cannot be used.
    SimulatedWorld(const std::filesystem::path& world_file, std::uint64_t seed);

    sim::Simulation& simulation() { return simulation_; }
    const sim::Simulation& simulation() const { return simulation_; }
    const sim::WorldSpec& spec() const { return world_->spec(); }
    // Steps the physics until its time reaches `t` (the mission clock's).
    void advance_to(double t);
    // The period at which a driving robot is looked at: the navigation's control period.
    double control_period() const;

    // A fault, now or at fault.at. Throws SpecError naming the field under
    // `where` for a fault that names nothing here.
    void inject(const sim::FaultSpec& fault, const std::string& where);
    double snr_db_at(const std::string& waypoint) const { return simulation_.snr_db_at(waypoint); }

    // The speech channel for `pattern`, made on first use (pocketsphinx loads its model once).
    speech::SpeechChannel& speech(const std::string& pattern);

private:
    std::shared_ptr<const sim::World> world_;
    sim::Simulation simulation_;
    std::map<std::string, std::unique_ptr<speech::SpeechChannel>> channels_;
};

}  // namespace plansim::mission
