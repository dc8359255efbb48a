#pragma once
// How loud a recording is from 100 to 500 Hz, frame by frame: where the
// voice's pitch and first formant hum through every vowel, nasal and voiced
// consonant, and where a /t/, an /f/ or an /s/ falls silent. In white noise
// pocketsphinx hears espeak-ng's "ninety" as "twenty" and "nine" as "five" at
// every frequency warp; on the recording the /n/ hums on where a /t/'s
// closure or an /f/ would be silent for 20 ms or more
// (docs/mission-text.md, "Spoken").
#include <string_view>
#include <vector>

#include "sim/speech/audio.hpp"

namespace plansim::speech {

class VoicingBand {
public:
    static constexpr double low_hz = 100.0, high_hz = 500.0;
    // A frame is silent in the band when it stands over the band's noise by
    // less than this share of what the band's loud frames (its loudest
    // tenth, the vowels) do.
    static constexpr double kSilentShare = 0.35;

    // recording: any rate above 1 kHz. Throws std::invalid_argument for a
    // lower one.
    explicit VoicingBand(const Audio& recording);

    // The longest run of 10 ms frames silent in the band that reaches into
    // [start_s, end_s), counted whole (a closure that began before start_s
    // too), in seconds. A single frame between silent ones (a stop's
    // release) is part of the run.
    double silence_at_s(double start_s, double end_s) const;

private:
    std::vector<double> band_db_;  // each frame over the band's noise
    double silent_under_db_ = 0.0;
};

// /p/, /t/, /k/: silent while the mouth is shut.
bool is_voiceless_stop(std::string_view phone);
// The stops, /ch/, and the fricatives /f/, /th/, /s/, /sh/, /hh/: said
// without the voice.
bool is_voiceless(std::string_view phone);
// The vowels, nasals, liquids and glides: voiced from their first frame.
bool is_sonorant(std::string_view phone);

}  // namespace plansim::speech
