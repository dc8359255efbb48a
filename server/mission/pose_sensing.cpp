#include "server/mission/pose_sensing.hpp"

#include <cmath>

namespace plansim::mission {

PoseSensing::PoseSensing(std::vector<SensingRule> rules, const pddl::Domain& domain, std::string robot)
    : rules_(std::move(rules)), robot_(std::move(robot)) {
    for (std::size_t i = 0; i < rules_.size(); ++i) {
        const std::string field = "sensing[" + std::to_string(i) + "]";
        if (rules_[i].from != "robot_pose")
            throw WorldError(field + ".from: only robot_pose can be sensed, not " + rules_[i].from);
        const pddl::PredicateDecl* p = domain.find_predicate(rules_[i].predicate);
        if (!p || p->parameters.size() != 2)
            throw WorldError(field + ".predicate: the domain has no predicate " + rules_[i].predicate +
                             " of a robot and a waypoint");
    }
}

void PoseSensing::update(SimulatedWorld& world, KnowledgeWriter& knowledge) const {
    const sim::Pose2 sensed = world.simulation().pose_estimate().pose;
    const std::vector<pddl::Name> objects = knowledge.kb().instances();
    for (const SensingRule& rule : rules_) {
        state::Changes changes;
        std::set<pddl::Atom> truth;
        for (const sim::WaypointSpec& w : world.spec().waypoints)
            if (std::hypot(sensed.x - w.pose.x, sensed.y - w.pose.y) <= rule.tolerance &&
                std::find(objects.begin(), objects.end(), w.name) != objects.end())
                truth.insert({rule.predicate, {{robot_}, {w.name}}});
        const std::vector<pddl::Atom> believed = knowledge.kb().propositions(rule.predicate, {robot_});
        for (const pddl::Atom& a : believed)
            if (!truth.count(a)) changes.deletes.push_back(a);
        for (const pddl::Atom& a : truth)
            if (std::find(believed.begin(), believed.end(), a) == believed.end()) changes.adds.push_back(a);
        knowledge.apply(changes, "sensor " + rule.from);
    }
}

}  // namespace plansim::mission
