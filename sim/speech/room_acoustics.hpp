#pragma once
// The room the robot speaks in: the utterance, padded with room tone, mixed
// with the room's noise at a signal-to-noise ratio, as a microphone in the room
// would record it. A quiet room still has a faint noise floor: the recogniser
// fails on pure digital silence. Deterministic for a seed.
#include <cstdint>

#include "sim/speech/audio.hpp"

namespace plansim::speech {

struct RoomNoise {
    // Speech power over noise power, in dB; a `noise` fault lowers it.
    double snr_db = 30.0;
};

struct RoomAcoustics {
    double padding_s = 0.4;        // room tone before and after the utterance
    double floor_db = -60.0;       // noise floor below the speech, present at any SNR
    double recorded_rms = 3000.0;  // level of the recording (speech plus noise), 16-bit units

    // Throws std::invalid_argument for empty audio, a negative padding or a
    // non-finite SNR.
    Audio play(const Audio& utterance, const RoomNoise& noise, std::uint64_t seed) const;
};

}  // namespace plansim::speech
