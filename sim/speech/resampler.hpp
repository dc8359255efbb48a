#pragma once
// Sample-rate conversion by a rational factor with a windowed-sinc polyphase
// filter (Blackman window, cut-off below the lower Nyquist frequency), as
// espeak-ng speaks at 22,050 Hz and pocketsphinx's model hears 16 kHz.
#include <vector>

#include "sim/speech/audio.hpp"

namespace plansim::speech {

class Resampler {
public:
    // Throws std::invalid_argument for non-positive rates.
    Resampler(int from_rate, int to_rate);

    // Throws std::invalid_argument when the audio is not at from_rate.
    Audio operator()(const Audio& audio) const;

private:
    int from_rate_;
    int to_rate_;
    long up_;    // to_rate / gcd
    long down_;  // from_rate / gcd
    int half_taps_;
    std::vector<std::vector<double>> phases_;  // up_ filters of 2 * half_taps_ taps
};

}  // namespace plansim::speech
