// A mission said in English over the world's own vocabulary, read into the
// goals, their order and the message's minutes:
//   "Remind rooms 1, 3 and 5 that the exam ends in 15 minutes."
//   "Tell exam room 2 there are ten minutes left, then go back to the dock."
//   "Visit every room except room 4."   "Notify all rooms, room 3 first."
// Every word must be understood: a word the reader cannot place is refused by
// name (with the nearest valid name), and a sentence with two readings is
// refused with both, never guessed. docs/mission-text.md lists what it reads.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "server/mission/command_vocabulary.hpp"
#include "server/mission/goal_order.hpp"

namespace plansim::mission {

struct UnderstoodMission {
    std::vector<std::string> goals;      // PDDL literals, in the order said
    GoalOrder order;                     // (before, after) pairs of goals
    std::map<std::string, int> minutes;  // waypoint -> minutes its message says
    std::vector<std::string> summary;    // each goal in words: "notify Room 1 (15 minutes)"
};

class TextError : public std::runtime_error {
public:
    TextError(std::string phrase, const std::string& message, std::string suggestion = {},
              std::vector<std::string> readings = {});
    // The words at fault as the user wrote them ("room 9").
    const std::string& phrase() const { return phrase_; }
    // The nearest valid name, when one is near.
    const std::string& suggestion() const { return suggestion_; }
    // For an ambiguous sentence: each reading in words.
    const std::vector<std::string>& readings() const { return readings_; }

private:
    std::string phrase_, suggestion_;
    std::vector<std::string> readings_;
};

// Throws TextError.
UnderstoodMission understand_text(const std::string& text, const CommandVocabulary& vocabulary);

}  // namespace plansim::mission
