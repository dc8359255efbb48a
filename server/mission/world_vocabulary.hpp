// The command vocabulary of a world: its waypoints and rooms by name, label
// and room number, and the verbs its domain can express, read from the
// operators the world's speak and navigate controllers run.
#pragma once

#include "planning/pddl/model.hpp"
#include "server/mission/command_vocabulary.hpp"
#include "server/mission/world.hpp"

namespace plansim::mission {

// Throws std::invalid_argument when the problem has no objects at all.
CommandVocabulary make_vocabulary(const WorldModel& world, const pddl::Domain& domain,
                                  const pddl::Problem& problem);

}  // namespace plansim::mission
