// A mission said aloud: the audio heard under the world's command grammar
// (command_grammar.hpp) by several recognisers, each listening through
// another vocal tract length (a frequency warp of the filter bank). A
// command every warp hears as the same mission is heard surely; where two
// warps hear different missions the command is refused with both readings,
// never guessed. In noise "ten" can become "fifty three", and a wrong number
// is a wrong mission.
//
// Warps can agree on a mistake: a burst of noise heard as one more room
// ("rooms two five and four") by all three. Such a word is squeezed into
// near the least time the model can give it, so a word that tells places or
// numbers apart, heard in under kShortestPhone_s a phone, refuses the command.
//
// Why not a score margin (the rival reading decoded without the number
// heard, as before): pocketsphinx normalises each frame's senone scores by
// the best of those its search evaluated, so the path scores of decodings
// under two grammars are not on one scale, and the margin refused right
// readings and passed wrong ones alike (docs/mission-text.md, "Spoken").
#pragma once

#include <array>
#include <memory>
#include <set>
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
    // The model's least is 30 ms a phone (three states, a 10 ms frame each).
    // Of 1,360 such words that 240 test hearings at three warps heard as
    // said, the shortest took 60 ms a phone; the six noise made up, 33 to 47.
    static constexpr double kShortestPhone_s = 0.045;
    // Heard with less noise than this below its level, a recording gets
    // white noise up to it (speech::raise_noise_floor): at 40 dB, another
    // number was heard for espeak-ng's -teen and -ty ("thirteen" as
    // "thirty") in 24 of 42 hearings, with the floor raised in 1.
    static constexpr double kQuietestNoise_dB = 20.0;

    // Throws std::runtime_error when the recogniser cannot start,
    // std::invalid_argument when no place of the world can be spoken.
    explicit CommandListener(const CommandVocabulary& vocabulary, speech::RecognizerOptions options = {});

    // recording: 16 kHz mono, heard with its noise floor raised to
    // kQuietestNoise_dB. Throws TextError when no warp hears a command, two
    // hear different missions (with the words they differ in and both
    // readings), or a word that decides the mission was heard too briefly.
    HeardCommand hear(const speech::Audio& recording);

    const CommandGrammar& grammar() const { return grammar_; }

private:
    // Throws TextError naming the first deciding word heard too briefly.
    void require_deciding_words_said(const speech::Transcript& heard) const;

    CommandVocabulary vocabulary_;
    CommandGrammar grammar_;
    // The words that tell one mission from another: numbers, and each word
    // that only one place's names have ("three", "dock"; not "room").
    std::set<std::string> deciding_words_;
    std::array<std::unique_ptr<speech::Recognizer>, warps.size()> recognizers_;
};

}  // namespace plansim::mission
