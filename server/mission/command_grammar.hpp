// The spoken form of the mission text (mission_text.hpp): a JSGF grammar over
// the same vocabulary, for the recogniser to hear a command with. Every
// sentence it produces is one the text reader understands; names spoken with
// a word the recogniser's dictionary lacks ("wp3") are left out of it and can
// still be typed.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "server/mission/command_vocabulary.hpp"

namespace plansim::mission {

struct CommandGrammar {
    std::string jsgf;
    std::vector<std::string> words;  // every word it can produce
};

// dictionary: the recogniser's (RecognizerOptions::dictionary). Throws
// std::invalid_argument when no place of the world can be spoken.
CommandGrammar command_grammar(const CommandVocabulary& vocabulary, const std::filesystem::path& dictionary);

// A number among a reading's words: words [begin, end), of the message's
// minutes or naming a room.
struct SpokenNumber {
    std::size_t begin = 0, end = 0;
    int value = 0;
    bool of_minutes = false;
};
std::vector<SpokenNumber> numbers_in(const std::vector<std::string>& words);

// A grammar of `words` as they are but for `number`, in whose place it says
// every other number `grammar` has there: minutes with their noun and verb
// agreeing ("there is one minute left", "there are nine minutes left"),
// rooms the world has; for a room in a spoken list, the list without it
// too ("rooms three and four" for "rooms three two and four"). For the best
// reading with another number (command_listener.hpp), so it leaves out the
// minutes that only add a word to those heard ("fifty three" for "fifty")
// and the -teen or -ty twin ("fifteen" for "fifty"), which fit nearly as
// well said or not. Empty when there is none.
std::string other_number_grammar(const CommandVocabulary& vocabulary, const CommandGrammar& grammar,
                                 const std::vector<std::string>& words, const SpokenNumber& number);

}  // namespace plansim::mission
