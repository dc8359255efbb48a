// Reads a mission said in English, typed ("text" in the spec) or spoken (a
// WAV), into the spec's goals, goal order and message minutes, against the
// vocabulary of the mission's world and PDDL (server/mission/mission_text.hpp).
// One recogniser per world is kept, built on the first spoken mission there.
// Thread-safe.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "planning/pddl/model.hpp"
#include "server/mission/command_listener.hpp"
#include "server/mission/mission_spec.hpp"
#include "server/world_catalog.hpp"

namespace plansim::server {

class MissionReader {
public:
    // spec.text read into goals, goal_order and message_minutes; the text
    // moves to spec.from_text with the goals in words. Throws
    // mission::TextError for a sentence it cannot map.
    mission::MissionSpec understand(mission::MissionSpec spec, const WorldEntry& world,
                                    const pddl::Model& model) const;

    // The WAV heard with the world's command grammar: its words become
    // spec.text, the transcript goes to from_text, then as understand().
    // Throws mission::TextError (nothing heard, a number unsure, a sentence
    // not mapped) or mission::SpecError("audio") for a WAV that is not one.
    mission::MissionSpec hear(std::string_view wav, mission::MissionSpec spec, const WorldEntry& world,
                              const pddl::Model& model);

    // A world removed or replaced: its recogniser goes.
    void forget(const std::string& world);

private:
    std::shared_ptr<mission::CommandListener> listener(const WorldEntry& world, const pddl::Model& model);

    std::mutex mutex_;
    std::map<std::string, std::shared_ptr<mission::CommandListener>> listeners_;
};

}  // namespace plansim::server
