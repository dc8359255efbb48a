// What a sentence may name in a world, and what each of its verbs asks of the
// domain: the vocabulary the mission text reader (mission_text.hpp) and the
// spoken-command grammar (command_grammar.hpp) share. world_vocabulary.hpp
// builds it from the world (waypoints, rooms, their labels) and the mission's
// PDDL, never from a list written for one world, so an imported map's rooms
// are words too. Plain data with lookups: it needs nothing of sim/.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace plansim::mission {

// What a clause asks for: tell the students there (notify), pass by (visit),
// or end up there (go).
enum class Verb { notify, visit, go };
std::string to_string(Verb verb);

// A waypoint a sentence may name, with every word sequence that names it
// ("wp 3", "room 3", "exam room 3"; numbers as digits).
struct Place {
    std::string waypoint;                         // the PDDL object
    std::string label;                            // how it is written back: "Room 3", "Lobby"
    std::optional<int> room_number;               // "Room 3" is room 3
    bool is_room = false;                         // one of the world's rooms ("every room")
    bool in_problem = false;                      // a PDDL object of the mission's problem
    std::vector<std::vector<std::string>> names;  // lower-case words
};

// The goal a verb makes of a waypoint: `predicate` with `args`, where the
// argument at `place_arg` is the waypoint ("(robot_at kenny ?)").
struct GoalShape {
    std::string predicate;
    std::vector<std::string> args;
    std::size_t place_arg = 0;
    std::string action;  // the operator that achieves it, for messages
};

struct CommandVocabulary {
    std::string world;
    std::vector<Place> places;
    std::map<Verb, GoalShape> shapes;  // the verbs this domain can express
    int default_minutes = 5;           // the message's minutes when a sentence gives none

    const Place* place(const std::string& waypoint) const;
    std::vector<const Place*> rooms() const;
    // "(notified wp3)"; the verb must have a shape.
    std::string goal(Verb verb, const std::string& waypoint) const;
    // "rooms 1–5", "rooms 1, 2 and 4": what a refusal lists.
    std::string room_numbers() const;
    std::string place_names() const;
};

// Lower-case words of a label or name, letters and digits apart ("wp3" ->
// "wp", "3"), numbers written as words turned into digits ("one" -> "1").
std::vector<std::string> name_words(const std::string& text);

}  // namespace plansim::mission
