#include "server/mission/unreachable_cause.hpp"

#include <algorithm>
#include <cstdio>
#include <set>

#include "planning/pddl/printer.hpp"

namespace plansim::mission {
namespace {

void objects_of(const pddl::Condition& c, std::set<std::string>& out) {
    for (const pddl::Term& t : c.atom.args)
        if (!t.is_variable()) out.insert(t.name);
    for (const pddl::Condition& child : c.children) objects_of(child, out);
}

bool mentions(const std::string& fact, const std::set<std::string>& objects) {
    return std::any_of(objects.begin(), objects.end(), [&](const std::string& o) {
        return fact.find(" " + o + " ") != std::string::npos || fact.find(" " + o + ")") != std::string::npos;
    });
}

std::string seconds(double t) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f s", t);
    return text;
}

std::string fault_text(const sim::ActiveFault& f) {
    const sim::FaultSpec& s = f.spec;
    const std::string since = " (fault " + f.id + ", since " + seconds(f.applied_at) + ")";
    switch (s.type) {
        case sim::FaultType::close_door: return s.door + " is closed" + since;
        case sim::FaultType::block_path:
            return "the corridor from " + s.from + " to " + s.to + " is blocked" + since;
        case sim::FaultType::obstacle: return "an obstacle stands in the way" + since;
        default: return "";
    }
}

// What the world shows: the goal's room behind a closed door, or the faults that cut the map.
std::string world_cause(const std::set<std::string>& objects, const SimulatedWorld& world) {
    const auto& faults = world.simulation().active_faults();
    for (const sim::RoomSpec& room : world.spec().rooms) {
        if (!objects.count(room.waypoint) || room.door.empty()) continue;
        for (const sim::ActiveFault& f : faults)
            if (f.spec.type == sim::FaultType::close_door && f.spec.door == room.door)
                return (room.label.empty() ? room.name : room.label) + " is behind " + room.door +
                       ", which is closed (fault " + f.id + ", since " + seconds(f.applied_at) + ")";
    }
    std::string cuts;
    for (const sim::ActiveFault& f : faults)
        if (const std::string t = fault_text(f); !t.empty()) cuts += (cuts.empty() ? "" : "; ") + t;
    return cuts.empty() ? "" : "no free way leads there: " + cuts;
}

// What the knowledge base lost: removed facts that name the goal's objects and are still false.
std::string knowledge_cause(const std::set<std::string>& objects, const UnreachableContext& c) {
    std::string out;
    std::set<std::string> told;
    for (const MissionEvent& e : c.events) {
        if (e.type != "fact_removed" || told.size() >= 3) continue;
        const std::string fact = e.data.value("fact", std::string());
        if (!mentions(fact, objects) || told.count(fact)) continue;
        bool still_false = false;
        try {
            still_false = !c.kb.query_state(std::vector<std::string>{fact}).all_true;
        } catch (const knowledge::KnowledgeError&) {
            continue;  // it names an object the knowledge base no longer has
        }
        if (still_false) {
            told.insert(fact);
            out += (out.empty() ? "" : "; ") + fact + " was removed at " + seconds(e.sim_time) + " by " +
                   e.data.value("source", std::string("?"));
        }
    }
    return out;
}

}  // namespace

std::string explain_unreachable(const GoalRecord& goal, const UnreachableContext& context) {
    if (!context.lost_robot.empty()) return context.lost_robot;
    std::set<std::string> objects;
    objects_of(goal.goal, objects);
    // The world's account is the one a user can act on; the facts lost are its echo in the knowledge base.
    std::string cause = context.world ? world_cause(objects, *context.world) : "";
    if (cause.empty()) cause = knowledge_cause(objects, context);
    if (cause.empty())
        cause = "no sequence of actions reaches it from the current state, even ignoring deletes";
    return "unreachable: " + cause;
}

}  // namespace plansim::mission
