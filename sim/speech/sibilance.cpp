#include "sim/speech/sibilance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sim/speech/noise_floor.hpp"

namespace plansim::speech {
namespace {

// One second-order section of a Butterworth high-pass (the audio EQ
// cookbook's), direct form II transposed.
class HighPass {
public:
    HighPass(double cutoff_hz, double sample_rate, double q) {
        const double w = 2.0 * std::numbers::pi * cutoff_hz / sample_rate;
        const double alpha = std::sin(w) / (2.0 * q), c = std::cos(w), a0 = 1.0 + alpha;
        b0_ = (1.0 + c) / 2.0 / a0;
        b1_ = -(1.0 + c) / a0;
        a1_ = -2.0 * c / a0;
        a2_ = (1.0 - alpha) / a0;
    }
    double operator()(double x) {
        const double y = b0_ * x + z1_;
        z1_ = b1_ * x - a1_ * y + z2_;
        z2_ = b0_ * x - a2_ * y;
        return y;
    }

private:
    double b0_, b1_, a1_, a2_, z1_ = 0.0, z2_ = 0.0;
};

double db(double power_ratio) { return 10.0 * std::log10(std::max(power_ratio, 1e-12)); }

std::vector<double> over_noise_db(const std::vector<double>& powers) {
    const double noise = quantile(powers, 0.1);
    std::vector<double> out;
    for (const double p : powers) out.push_back(db(p / noise));
    return out;
}

// The largest of `frames` in [start_s, end_s), 10 ms a frame; the frame at
// start_s when the span is shorter than one, 0 when there are none.
double loudest(const std::vector<double>& frames, double start_s, double end_s) {
    if (frames.empty()) return 0.0;
    const auto frame_at = [&](double s) {
        return std::clamp<std::ptrdiff_t>(std::lround(s * 100.0), 0, std::ssize(frames) - 1);
    };
    const std::ptrdiff_t first = frame_at(start_s);
    const std::ptrdiff_t last = std::clamp<std::ptrdiff_t>(frame_at(end_s), first + 1, std::ssize(frames));
    return *std::max_element(frames.begin() + first, frames.begin() + last);
}

}  // namespace

HighBand::HighBand(const Audio& recording) {
    if (recording.sample_rate <= 2 * cutoff_hz)
        throw std::invalid_argument("high band: audio at " + std::to_string(recording.sample_rate) +
                                    " Hz has nothing above " + std::to_string(cutoff_hz) + " Hz");
    // Fourth order (two sections, Q of a Butterworth's poles): the vowels'
    // harmonics below 4 kHz are 40-60 dB louder than a fricative above it.
    HighPass first(cutoff_hz, recording.sample_rate, 0.5412),
        second(cutoff_hz, recording.sample_rate, 1.3066);
    std::vector<double> band(recording.samples.size());
    std::transform(recording.samples.begin(), recording.samples.end(), band.begin(),
                   [&](std::int16_t s) { return second(first(s)); });
    const std::size_t frame = static_cast<std::size_t>(recording.sample_rate / 100);
    band_db_ = over_noise_db(frame_powers(band, frame));
    const std::vector<double> whole = frame_powers(recording.samples, frame);
    speech_db_ = db(quantile(whole, 0.9) / quantile(whole, 0.1));
}

double HighBand::peak_db(double start_s, double end_s) const { return loudest(band_db_, start_s, end_s); }

bool is_sibilant(std::string_view phone) {
    return phone == "S" || phone == "Z" || phone == "SH" || phone == "ZH";
}

bool is_weak_fricative(std::string_view phone) {
    return phone == "F" || phone == "V" || phone == "TH" || phone == "DH";
}

}  // namespace plansim::speech
