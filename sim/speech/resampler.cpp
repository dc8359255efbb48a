#include "sim/speech/resampler.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

namespace plansim::speech {
namespace {

constexpr int zero_crossings = 16;  // filter half-length, in periods of the cut-off

double sinc(double x) { return x == 0.0 ? 1.0 : std::sin(std::numbers::pi * x) / (std::numbers::pi * x); }

double blackman(double x) {  // x in [-1, 1]
    if (std::abs(x) >= 1.0) return 0.0;
    const double a = std::numbers::pi * (x + 1.0);
    return 0.42 - 0.5 * std::cos(a) + 0.08 * std::cos(2.0 * a);
}

}  // namespace

Resampler::Resampler(int from_rate, int to_rate) : from_rate_(from_rate), to_rate_(to_rate) {
    if (from_rate <= 0 || to_rate <= 0)
        throw std::invalid_argument("resampler: rates must be positive, got " + std::to_string(from_rate) +
                                    " -> " + std::to_string(to_rate));
    const long g = std::gcd(from_rate, to_rate);
    up_ = to_rate / g;
    down_ = from_rate / g;
    // Cut-off at 90% of the lower Nyquist frequency, in cycles per input sample,
    // leaving the window's transition band room below it.
    const double cutoff = 0.9 * 0.5 * std::min(1.0, static_cast<double>(to_rate) / from_rate);
    half_taps_ = static_cast<int>(std::ceil(zero_crossings / (2.0 * cutoff)));
    phases_.assign(up_, std::vector<double>(2 * half_taps_));
    for (long phase = 0; phase < up_; ++phase) {
        const double frac = static_cast<double>(phase) / up_;  // output lies frac input samples past its base
        double sum = 0.0;
        for (int j = 0; j < 2 * half_taps_; ++j) {
            const double t = (j - half_taps_ + 1) - frac;
            const double h = 2.0 * cutoff * sinc(2.0 * cutoff * t) * blackman(t / half_taps_);
            phases_[phase][j] = h;
            sum += h;
        }
        for (double& h : phases_[phase]) h /= sum;  // unit gain at DC for every phase
    }
}

Audio Resampler::operator()(const Audio& audio) const {
    if (audio.sample_rate != from_rate_)
        throw std::invalid_argument("resampler: audio at " + std::to_string(audio.sample_rate) +
                                    " Hz, expected " + std::to_string(from_rate_) + " Hz");
    Audio out;
    out.sample_rate = to_rate_;
    const long in_count = static_cast<long>(audio.samples.size());
    const long out_count = in_count * up_ / down_;
    out.samples.resize(out_count);
    for (long n = 0; n < out_count; ++n) {
        const long base = n * down_ / up_;
        const auto& taps = phases_[n * down_ % up_];
        double acc = 0.0;
        for (int j = 0; j < 2 * half_taps_; ++j) {
            const long k = base + j - half_taps_ + 1;
            if (k >= 0 && k < in_count) acc += taps[j] * audio.samples[k];
        }
        out.samples[n] = static_cast<std::int16_t>(std::clamp(std::lround(acc), -32768L, 32767L));
    }
    return out;
}

}  // namespace plansim::speech
