#include "sim/speech/voicing.hpp"

#include <algorithm>
#include <array>
#include <span>
#include <stdexcept>
#include <string>

#include "sim/speech/biquad.hpp"
#include "sim/speech/noise_floor.hpp"

namespace plansim::speech {

VoicingBand::VoicingBand(const Audio& recording) {
    if (recording.sample_rate <= 2 * high_hz)
        throw std::invalid_argument("voicing band: audio at " + std::to_string(recording.sample_rate) +
                                    " Hz has no band up to " + std::to_string(high_hz) + " Hz");
    // Fourth order above (two sections, Q of a Butterworth's poles): the
    // second formant and a fricative's noise lie just above 500 Hz.
    const double rate = recording.sample_rate;
    band_db_ = band_frames_db(
        recording, {Biquad::high_pass(low_hz, rate, 0.7071), Biquad::low_pass(high_hz, rate, 0.5412),
                    Biquad::low_pass(high_hz, rate, 1.3066)});
    silent_under_db_ = kSilentShare * quantile(band_db_, 0.9);
}

double VoicingBand::silence_at_s(double start_s, double end_s) const {
    const std::span<const double> window = frames_between(band_db_, start_s, end_s);
    const std::ptrdiff_t first = window.data() - band_db_.data(), last = first + std::ssize(window);
    const std::ptrdiff_t frames = std::ssize(band_db_);
    const auto under = [&](std::ptrdiff_t f) {
        return f >= 0 && f < frames && band_db_[f] < silent_under_db_;
    };
    // A stop's release bursts across the band for a frame: a single frame
    // between silent ones is part of the silence.
    const auto silent = [&](std::ptrdiff_t f) { return under(f) || (under(f - 1) && under(f + 1)); };
    std::ptrdiff_t longest = 0;
    for (std::ptrdiff_t f = first; f < last; ++f) {
        if (!silent(f)) continue;
        std::ptrdiff_t begin = f;
        while (begin > 0 && silent(begin - 1)) --begin;
        while (f < frames && silent(f)) ++f;
        longest = std::max(longest, f - begin);
    }
    return 0.01 * static_cast<double>(longest);
}

bool is_voiceless_stop(std::string_view phone) { return phone == "P" || phone == "T" || phone == "K"; }

bool is_voiceless(std::string_view phone) {
    return is_voiceless_stop(phone) || phone == "CH" || phone == "F" || phone == "TH" || phone == "S" ||
           phone == "SH" || phone == "HH";
}

bool is_sonorant(std::string_view phone) {
    static constexpr std::array<std::string_view, 22> sonorants = {
        "AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER", "EY", "IH", "IY",
        "OW", "OY", "UH", "UW", "M",  "N",  "NG", "L",  "R",  "W",  "Y"};
    return std::find(sonorants.begin(), sonorants.end(), phone) != sonorants.end();
}

}  // namespace plansim::speech
