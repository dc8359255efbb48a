#pragma once
// A recording's noise, measured on the recording itself: between words and in
// the room tone around them there is nothing else, so the quietest tenth of its
// 10 ms frames is the noise's power, whatever the room.
#include <cstdint>
#include <span>
#include <vector>

namespace plansim::speech {

// The mean power of each whole `frame` samples.
std::vector<double> frame_powers(std::span<const double> samples, std::size_t frame);
std::vector<double> frame_powers(std::span<const std::int16_t> samples, std::size_t frame);

// The value below which the fraction `q` of `values` lie (0.1: the quietest
// tenth's, the noise); 0 for none.
double quantile(std::vector<double> values, double q);

}  // namespace plansim::speech
