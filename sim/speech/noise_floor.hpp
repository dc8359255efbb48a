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

// Each of `powers` over their quietest tenth (the noise), in dB.
std::vector<double> over_noise_db(const std::vector<double>& powers);

// A power ratio in dB; -120 for none.
double to_db(double power_ratio);

// The part of `frames`, 10 ms each from the recording's start, that
// [start_s, end_s) covers: at least the frame at start_s; empty when there
// are no frames.
std::span<const double> frames_between(const std::vector<double>& frames, double start_s, double end_s);

}  // namespace plansim::speech
