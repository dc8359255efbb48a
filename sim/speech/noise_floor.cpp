#include "sim/speech/noise_floor.hpp"

#include <algorithm>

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

}  // namespace plansim::speech
