// A mission said aloud: the audio heard under the world's command grammar
// (command_grammar.hpp) by several recognisers, each listening through
// another vocal tract length (a frequency warp of the filter bank). A
// command every warp hears as the same mission is heard surely; where two
// warps hear different missions the command is refused with both readings,
// never guessed. In noise "ten" can become "fifty three", and a wrong number
// is a wrong mission.
//
// Why not a score margin (the rival reading decoded without the number
// heard, as before): pocketsphinx normalises each frame's senone scores by
// the best of those its search evaluated, so the path scores of decodings
// under two grammars are not on one scale, and the margin refused right
// readings and passed wrong ones alike (docs/mission-text.md, "Spoken").
#pragma once

#include <array>
#include <memory>
#include <string>

#include "server/mission/command_grammar.hpp"
#include "server/mission/command_vocabulary.hpp"
#include "sim/speech/audio.hpp"
#include "sim/speech/recognizer.hpp"

namespace plansim::mission {

struct HeardCommand {
    std::string text;  // the words heard at the model's own warp (or the first that heard any), lower case
    int hearings = 0;  // how many warps heard a command; the others heard none at all
    double decode_ms = 0;  // wall-clock time of the decodings, which run side by side
};

class CommandListener {
public:
    // The model's own warp, then a shorter and a longer vocal tract: about
    // the spread between speakers of one sex.
    static constexpr std::array<double, 3> warps = {1.0, 0.9, 1.1};

    // Throws std::runtime_error when the recogniser cannot start,
    // std::invalid_argument when no place of the world can be spoken.
    explicit CommandListener(const CommandVocabulary& vocabulary, speech::RecognizerOptions options = {});

    // audio: 16 kHz mono. Throws TextError when no warp hears a command, or
    // two hear different missions (with the words they differ in and both
    // readings).
    HeardCommand hear(const speech::Audio& audio);

    const CommandGrammar& grammar() const { return grammar_; }

private:
    CommandVocabulary vocabulary_;
    CommandGrammar grammar_;
    std::array<std::unique_ptr<speech::Recognizer>, warps.size()> recognizers_;
};

}  // namespace plansim::mission
