#include "sim/speech/sibilance.hpp"

#include <algorithm>
#include <stdexcept>

#include "sim/speech/biquad.hpp"
#include "sim/speech/noise_floor.hpp"

namespace plansim::speech {

HighBand::HighBand(const Audio& recording) {
    if (recording.sample_rate <= 2 * cutoff_hz)
        throw std::invalid_argument("high band: audio at " + std::to_string(recording.sample_rate) +
                                    " Hz has nothing above " + std::to_string(cutoff_hz) + " Hz");
    // Fourth order (two sections, Q of a Butterworth's poles): the vowels'
    // harmonics below 4 kHz are 40-60 dB louder than a fricative above it.
    band_db_ = band_frames_db(recording, {Biquad::high_pass(cutoff_hz, recording.sample_rate, 0.5412),
                                          Biquad::high_pass(cutoff_hz, recording.sample_rate, 1.3066)});
    const std::vector<double> whole =
        frame_powers(recording.samples, static_cast<std::size_t>(recording.sample_rate / 100));
    speech_db_ = to_db(quantile(whole, 0.9) / quantile(whole, 0.1));
}

double HighBand::peak_db(double start_s, double end_s) const {
    const std::span<const double> span = frames_between(band_db_, start_s, end_s);
    return span.empty() ? 0.0 : *std::max_element(span.begin(), span.end());
}

bool is_sibilant(std::string_view phone) {
    return phone == "S" || phone == "Z" || phone == "SH" || phone == "ZH";
}

bool is_weak_fricative(std::string_view phone) {
    return phone == "F" || phone == "V" || phone == "TH" || phone == "DH";
}

}  // namespace plansim::speech
