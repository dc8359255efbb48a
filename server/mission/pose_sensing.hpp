// Passive sensing (the world file's "sensing" rules): keeps a predicate of the
// knowledge base true to the simulation, as ROSPlan's sensing interface keeps
// robot_at true to amcl_pose. A rule {"predicate": "robot_at", "from":
// "robot_pose", "tolerance": 0.3} makes (robot_at kenny wpN) true exactly when
// the sensed pose is within 0.3 m of waypoint wpN. Each change is a fact event
// whose source is the sensor.
#pragma once

#include <vector>

#include "server/mission/knowledge_writer.hpp"
#include "server/mission/simulated_world.hpp"
#include "server/mission/world.hpp"

namespace plansim::mission {

class PoseSensing {
public:
    // Throws WorldError for a rule it cannot serve (another source, a
    // predicate the domain lacks or that is not (robot, waypoint)).
    PoseSensing(std::vector<SensingRule> rules, const pddl::Domain& domain, std::string robot);

    // Brings the knowledge base in line with the sensed pose.
    void update(SimulatedWorld& world, KnowledgeWriter& knowledge) const;

private:
    std::vector<SensingRule> rules_;
    std::string robot_;
};

}  // namespace plansim::mission
