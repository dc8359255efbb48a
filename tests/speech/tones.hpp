#pragma once
// Test audio built from tones, for the band measures (sibilance, voicing):
// what a band holds is known exactly when the utterance is a tone.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "sim/speech/audio.hpp"

namespace plansim::speech::testing {

// `seconds` of a 16 kHz tone at `hz` (0: silence), appended to `audio`.
inline void append_tone(Audio& audio, double hz, double seconds) {
    for (int i = 0; i < static_cast<int>(16000 * seconds); ++i)
        audio.samples.push_back(
            static_cast<std::int16_t>(std::lround(5000 * std::sin(2 * std::numbers::pi * hz * i / 16000))));
}

constexpr double kPad_s = 0.4;  // RoomAcoustics' room tone before the utterance

}  // namespace plansim::speech::testing
