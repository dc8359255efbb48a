// The exam-reminder mission scaled to N rooms, as PDDL problem text, so the
// planner can be measured (and tested) on missions larger than the shipped
// five-room one: kenny starts in the lobby wp0 and must notify rooms wp1..wpN.
#pragma once

#include <cstdint>
#include <string>

namespace plansim::scenario {

// A problem for pddl/exam_reminder/domain.pddl (`distance_variant` false) or
// domain_distance.pddl (true). Every waypoint is connected to every other one,
// as in the shipped problems. The distance variant places the rooms on a
// campus: buildings branch off one main corridor through the lobby, rooms
// line both sides of each building's corridor, and a distance is the length
// of the corridor walk between two doors. `seed` only jitters that layout
// (the paper's domain has no geometry); the same arguments always give the
// same text. Throws std::invalid_argument when `rooms` < 1.
std::string exam_reminder_problem(int rooms, bool distance_variant, uint64_t seed = 1);

}  // namespace plansim::scenario
