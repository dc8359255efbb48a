// How a world that runs the exam reminder wires its operators to the loop:
// goto_waypoint drives, notify_waypoint speaks, every other operator is
// symbolic, and robot_at is sensed from the robot's pose. The campus and
// every imported world are wired alike.
#pragma once

#include <nlohmann/json.hpp>

namespace plansim::assets {

inline void wire_exam_reminder(nlohmann::ordered_json& world) {
    world["controllers"] = {
        {"goto_waypoint", {{"type", "navigate"}}},
        {"notify_waypoint", {{"type", "speak"}, {"message", "The exam ends in {minutes} minutes."}}},
        {"*", {{"type", "symbolic"}}}};
    world["sensing"] = nlohmann::ordered_json::array(
        {{{"predicate", "robot_at"}, {"from", "robot_pose"}, {"tolerance", 0.3}}});
}

}  // namespace plansim::assets
