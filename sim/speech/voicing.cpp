#include "sim/speech/voicing.hpp"

#include <algorithm>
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

double VoicingBand::longest_silence_s(double start_s, double end_s) const {
    int longest = 0, run = 0;
    for (const double level : frames_between(band_db_, start_s, end_s)) {
        run = level < silent_under_db_ ? run + 1 : 0;
        longest = std::max(longest, run);
    }
    return 0.01 * longest;
}

bool is_voiceless_stop(std::string_view phone) { return phone == "P" || phone == "T" || phone == "K"; }

bool is_voiceless(std::string_view phone) {
    return is_voiceless_stop(phone) || phone == "CH" || phone == "F" || phone == "TH" || phone == "S" ||
           phone == "SH" || phone == "HH";
}

}  // namespace plansim::speech
