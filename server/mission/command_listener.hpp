// A mission said aloud: the recogniser's best reading of the audio under the
// world's command grammar (command_grammar.hpp), with each number in it
// weighed against the best reading of a grammar without that number. In
// noise "ten" can become "fifty three", and a wrong number is a wrong
// mission: when the rival reading scores close, the number is refused, never
// guessed.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "server/mission/command_grammar.hpp"
#include "server/mission/command_vocabulary.hpp"
#include "sim/speech/audio.hpp"
#include "sim/speech/recognizer.hpp"

namespace plansim::mission {

struct HeardCommand {
    std::string text;                   // the words heard, lower case
    std::optional<int> weakest_margin;  // the closest rival's path-score gap over the numbers heard
    double decode_ms = 0;               // all decodings together
};

class CommandListener {
public:
    // A rival within this many log-domain score units of the reading heard
    // makes its number unsure. Set from espeak-ng's voices at 10-20 dB SNR
    // (tests/mission/spoken_command_test.cpp prints the margins).
    static constexpr int min_margin = 250;

    // Throws std::runtime_error when the recogniser cannot start,
    // std::invalid_argument when no place of the world can be spoken.
    explicit CommandListener(const CommandVocabulary& vocabulary, speech::RecognizerOptions options = {});

    // audio: 16 kHz mono. Throws TextError when nothing is heard, or a
    // number heard is unsure (with the two readings).
    HeardCommand hear(const speech::Audio& audio);

    const CommandGrammar& grammar() const { return grammar_; }

private:
    CommandVocabulary vocabulary_;
    std::filesystem::path dictionary_;
    CommandGrammar grammar_;
    speech::Recognizer recognizer_;
};

}  // namespace plansim::mission
