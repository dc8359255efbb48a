#pragma once
// How loud a recording is above 4 kHz, frame by frame: where /s/ and /z/ put
// their energy, nearly as much as the vowels have in all, and /f/ and /th/
// far less. In white noise pocketsphinx's cepstra (13 coefficients over
// filters to 6.8 kHz, each utterance's mean removed) blur the two, and
// "sixty" is heard as "fifty" at every frequency warp. On the recording the
// /s/ of espeak-ng's voices peaks 3-7 dB under the vowels' level over the
// noise (speech_db), the /f/ and /th/ 11 dB or more under it at 10 dB SNR,
// 14 or more at 20 (docs/mission-text.md, "Spoken").
#include <string_view>
#include <vector>

#include "sim/speech/audio.hpp"

namespace plansim::speech {

class HighBand {
public:
    static constexpr double cutoff_hz = 4000.0;

    // recording: 16 kHz mono (any rate with a band above the cutoff works).
    // Throws std::invalid_argument when its rate has no band above the cutoff.
    explicit HighBand(const Audio& recording);

    // The loudest 10 ms frame of [start_s, end_s) above 4 kHz, in dB over the
    // band's noise (its quietest tenth of frames); the frame at start_s when
    // the span is shorter than one.
    double peak_db(double start_s, double end_s) const;

    // How far the recording's loudest tenth of frames (its vowels) stands
    // over its quietest tenth (its noise), all frequencies, in dB: what a
    // sibilant's peak in the band comes within a few dB of. Not the mean
    // level, which the silence around a short command pulls down, nor one
    // word's vowel, which differs from word to word.
    double speech_db() const { return speech_db_; }

private:
    std::vector<double> band_db_;  // each frame over the band's noise
    double speech_db_ = 0.0;
};

// /s/, /z/, /sh/, /zh/ in the dictionary's phones: loud above 4 kHz.
bool is_sibilant(std::string_view phone);
// /f/, /v/, /th/, /dh/: the fricatives that are not.
bool is_weak_fricative(std::string_view phone);

}  // namespace plansim::speech
