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

}  // namespace plansim::mission
