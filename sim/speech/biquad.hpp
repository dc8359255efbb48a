#pragma once
// One second-order section of a Butterworth filter (the audio EQ cookbook's),
// direct form II transposed: what the band measures (sibilance.hpp,
// voicing.hpp) cascade to isolate a band of a recording.
#include <cmath>
#include <numbers>
#include <vector>

#include "sim/speech/audio.hpp"
#include "sim/speech/noise_floor.hpp"

namespace plansim::speech {

class Biquad {
public:
    // q: the pole pair's quality; 0.7071 for a second-order Butterworth,
    // 0.5412 and 1.3066 for the two sections of a fourth-order one.
    static Biquad high_pass(double cutoff_hz, double sample_rate, double q) {
        return Biquad(cutoff_hz, sample_rate, q, true);
    }
    static Biquad low_pass(double cutoff_hz, double sample_rate, double q) {
        return Biquad(cutoff_hz, sample_rate, q, false);
    }

    double operator()(double x) {
        const double y = b0_ * x + z1_;
        z1_ = b1_ * x - a1_ * y + z2_;
        z2_ = b0_ * x - a2_ * y;  // b2 equals b0 for both kinds
        return y;
    }

private:
    Biquad(double cutoff_hz, double sample_rate, double q, bool high) {
        const double w = 2.0 * std::numbers::pi * cutoff_hz / sample_rate;
        const double alpha = std::sin(w) / (2.0 * q), c = std::cos(w), a0 = 1.0 + alpha;
        b0_ = (high ? 1.0 + c : 1.0 - c) / 2.0 / a0;
        b1_ = (high ? -(1.0 + c) : 1.0 - c) / a0;
        a1_ = -2.0 * c / a0;
        a2_ = (1.0 - alpha) / a0;
    }

    double b0_, b1_, a1_, a2_, z1_ = 0.0, z2_ = 0.0;
};

// `recording` through each of `sections` in turn, as the power of each 10 ms
// frame over the band's noise (its quietest tenth), in dB: the frames both
// band measures compare.
inline std::vector<double> band_frames_db(const Audio& recording, std::vector<Biquad> sections) {
    std::vector<double> band;
    band.reserve(recording.samples.size());
    for (double x : recording.samples) {
        for (Biquad& section : sections) x = section(x);
        band.push_back(x);
    }
    return over_noise_db(frame_powers(band, static_cast<std::size_t>(recording.sample_rate / 100)));
}

}  // namespace plansim::speech
