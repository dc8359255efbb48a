#pragma once
// Mono 16-bit PCM audio: what the synthesiser makes, the room mixes and the
// recogniser hears.
#include <cstdint>
#include <vector>

namespace plansim::speech {

struct Audio {
    int sample_rate = 0;
    std::vector<std::int16_t> samples;

    double seconds() const {
        return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0.0;
    }
    bool operator==(const Audio&) const = default;
};

}  // namespace plansim::speech
