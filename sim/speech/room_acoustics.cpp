#include "sim/speech/room_acoustics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <span>
#include <stdexcept>
#include <vector>

#include "sim/speech/noise_floor.hpp"

namespace plansim::speech {
namespace {

// Box-Muller on std::mt19937_64, whose output the standard fixes; the
// standard's normal_distribution is not the same on every library.
class GaussianNoise {
public:
    explicit GaussianNoise(std::uint64_t seed) : bits_(seed) {}
    double next() {
        if (have_spare_) {
            have_spare_ = false;
            return spare_;
        }
        const double u1 = (static_cast<double>(bits_() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
        const double u2 = static_cast<double>(bits_() >> 11) * 0x1.0p-53;          // [0, 1)
        const double r = std::sqrt(-2.0 * std::log(u1));
        spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
        have_spare_ = true;
        return r * std::cos(2.0 * std::numbers::pi * u2);
    }

private:
    std::mt19937_64 bits_;
    double spare_ = 0.0;
    bool have_spare_ = false;
};

double rms(std::span<const std::int16_t> samples) {
    double sum = 0.0;
    for (std::int16_t s : samples) sum += static_cast<double>(s) * s;
    return samples.empty() ? 0.0 : std::sqrt(sum / samples.size());
}

}  // namespace

Audio RoomAcoustics::play(const Audio& utterance, const RoomNoise& noise, std::uint64_t seed) const {
    if (utterance.samples.empty() || utterance.sample_rate <= 0)
        throw std::invalid_argument("room: nothing to play (empty audio)");
    if (!std::isfinite(noise.snr_db)) throw std::invalid_argument("room: snr_db must be a finite number");
    if (padding_s < 0.0) throw std::invalid_argument("room: padding_s must not be negative");
    const double speech_rms = rms(utterance.samples);
    if (speech_rms == 0.0) throw std::invalid_argument("room: the utterance is silent");

    // Scale speech and noise so the recording has recorded_rms overall, like a
    // microphone's gain control: loud noise does not clip, it buries the speech.
    const double noise_ratio = std::pow(10.0, -noise.snr_db / 20.0);  // noise rms / speech rms
    const double floor_ratio = std::pow(10.0, floor_db / 20.0);
    const double total = std::sqrt(1.0 + noise_ratio * noise_ratio + floor_ratio * floor_ratio);
    const double speech_gain = recorded_rms / total / speech_rms;
    const double noise_sigma = recorded_rms / total * std::hypot(noise_ratio, floor_ratio);

    const auto pad = static_cast<std::size_t>(std::lround(padding_s * utterance.sample_rate));
    Audio heard;
    heard.sample_rate = utterance.sample_rate;
    heard.samples.resize(utterance.samples.size() + 2 * pad);
    GaussianNoise gauss(seed);
    for (std::size_t i = 0; i < heard.samples.size(); ++i) {
        double v = noise_sigma * gauss.next();
        if (i >= pad && i - pad < utterance.samples.size()) v += speech_gain * utterance.samples[i - pad];
        heard.samples[i] = static_cast<std::int16_t>(std::clamp(std::lround(v), -32768L, 32767L));
    }
    return heard;
}

Audio raise_noise_floor(const Audio& recording, double snr_db, std::uint64_t seed) {
    const std::size_t frame = std::max(1, recording.sample_rate / 100);
    const std::vector<double> powers = frame_powers(recording.samples, frame);
    if (powers.empty()) return recording;
    const double noise_power = quantile(powers, 0.1);
    const double level = rms(recording.samples);
    const double wanted_power = level * level * std::pow(10.0, -snr_db / 10.0);
    if (noise_power >= wanted_power) return recording;
    Audio out = recording;
    GaussianNoise gauss(seed);
    const double sigma = std::sqrt(wanted_power - noise_power);
    for (std::int16_t& s : out.samples)
        s = static_cast<std::int16_t>(std::clamp(std::lround(s + sigma * gauss.next()), -32768L, 32767L));
    return out;
}

}  // namespace plansim::speech
