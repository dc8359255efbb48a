#pragma once
// Text to speech with espeak-ng. espeak-ng keeps its state in globals, hangs
// when terminated and initialised again, and lets one utterance change the
// next; so it runs in a synthesis server process, forked on the first
// synthesis, which initialises it once and forks a child from that state for
// each utterance. Synthesizers may be used from any thread; the server takes
// one request at a time. Synthesis is deterministic: the same text and options
// give the same samples, whatever was synthesised before.
#include <string>

#include "sim/speech/audio.hpp"

namespace plansim::speech {

struct VoiceOptions {
    std::string voice = "en-us";  // an espeak-ng voice name
    // espeak-ng allows 80..450; its normal 175 was heard better than 130 or 150.
    int words_per_minute = 175;
};

class Synthesizer {
public:
    // Throws std::invalid_argument for a rate out of range and
    // std::runtime_error when espeak-ng cannot start or lacks the voice.
    explicit Synthesizer(VoiceOptions options = {});

    // The utterance at espeak-ng's own rate (22,050 Hz), without leading or
    // trailing padding. Throws std::runtime_error when espeak-ng fails.
    Audio synthesize(const std::string& text) const;

    const VoiceOptions& options() const { return options_; }

private:
    VoiceOptions options_;
};

}  // namespace plansim::speech
