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

// The recording with its noise at least `snr_db` below its level: white noise
// added where it is quieter than that (a clean WAV, a synthesised voice), none
// where it is as noisy already. The level is the whole recording's rms, the
// noise the quietest tenth of its 10 ms frames.
Audio raise_noise_floor(const Audio& recording, double snr_db, std::uint64_t seed);

}  // namespace plansim::speech
