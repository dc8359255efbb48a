#include "sim/speech/noise_floor.hpp"

#include <algorithm>
#include <cmath>

namespace plansim::speech {
namespace {

template <typename Sample>
std::vector<double> powers_of(std::span<const Sample> samples, std::size_t frame) {
    std::vector<double> out;
    for (std::size_t at = 0; frame > 0 && at + frame <= samples.size(); at += frame) {
        double sum = 0.0;
        for (const Sample s : samples.subspan(at, frame)) sum += static_cast<double>(s) * s;
        out.push_back(sum / static_cast<double>(frame));
    }
    return out;
}

}  // namespace

std::vector<double> frame_powers(std::span<const double> samples, std::size_t frame) {
    return powers_of(samples, frame);
}

std::vector<double> frame_powers(std::span<const std::int16_t> samples, std::size_t frame) {
    return powers_of(samples, frame);
}

double quantile(std::vector<double> values, double q) {
    if (values.empty()) return 0.0;
    const auto at = values.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), at, values.end());
    return *at;
}

std::vector<double> over_noise_db(const std::vector<double>& powers) {
    const double noise = quantile(powers, 0.1);
    std::vector<double> out;
    for (const double p : powers) out.push_back(to_db(p / noise));
    return out;
}

double to_db(double power_ratio) { return 10.0 * std::log10(std::max(power_ratio, 1e-12)); }

std::span<const double> frames_between(const std::vector<double>& frames, double start_s, double end_s) {
    if (frames.empty()) return {};
    const auto frame_at = [&](double s) {
        return std::clamp<std::ptrdiff_t>(std::lround(s * 100.0), 0, std::ssize(frames) - 1);
    };
    const std::ptrdiff_t first = frame_at(start_s);
    const std::ptrdiff_t last = std::clamp<std::ptrdiff_t>(frame_at(end_s), first + 1, std::ssize(frames));
    return std::span<const double>(frames).subspan(first, last - first);
}

}  // namespace plansim::speech
