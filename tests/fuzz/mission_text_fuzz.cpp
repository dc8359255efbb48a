// Fuzz target: the mission text reader, on any bytes as a sentence, over a
// campus-like vocabulary built by hand (the world's reader needs sim/; this
// target must not). A sentence it cannot map must end in TextError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "server/mission/command_vocabulary.hpp"
#include "server/mission/mission_text.hpp"

namespace {

using namespace plansim::mission;

CommandVocabulary campus_like() {
    CommandVocabulary v;
    v.world = "campus";
    auto place = [&](std::string wp, std::string label, std::optional<int> room) {
        Place p;
        p.waypoint = wp;
        p.label = label;
        p.room_number = room;
        p.is_room = room.has_value();
        p.in_problem = wp != "attic";
        p.names = {name_words(wp), name_words(label)};
        if (room) p.names.push_back(name_words("exam room " + std::to_string(*room)));
        v.places.push_back(p);
    };
    place("dock", "Dock", std::nullopt);
    place("wp0", "Lobby", std::nullopt);
    place("attic", "Attic", std::nullopt);
    for (int n = 1; n <= 5; ++n) place("wp" + std::to_string(n), "Room " + std::to_string(n), n);
    v.shapes[Verb::notify] = {"notified", {"?"}, 0, "notify_waypoint"};
    v.shapes[Verb::visit] = {"visited", {"?"}, 0, "goto_waypoint"};
    v.shapes[Verb::go] = {"robot_at", {"kenny", "?"}, 1, "goto_waypoint"};
    return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const CommandVocabulary v = campus_like();
    try {
        understand_text(std::string(reinterpret_cast<const char*>(data), size), v);
    } catch (const TextError&) {
    }
    return 0;
}
