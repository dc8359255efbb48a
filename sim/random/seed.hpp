// Every random stream of a run draws from its own seed, derived from the
// run's one seed: the physics, the pose sensor, each navigation goal and its
// re-plans, each utterance's room noise, each symbolic action. Derivation,
// not addition, so that streams never overlap (seed s, stream 1 and seed
// s + 1, stream 0 are unrelated) and adding a draw to one stream never shifts
// another. A consumer that takes fewer bits (OMPL's and ODE's 32-bit seeds)
// takes the low bits of a derived seed, which are as well mixed as the rest.
#pragma once

#include <cstdint>

namespace plansim::sim {

// The streams directly under a run's seed.
enum class SeedStream : std::uint64_t { physics = 1, pose_sensor, navigation, speech, symbolic_action };

// SplitMix64's finaliser over the pair; never 0 (some generators refuse 0).
constexpr std::uint64_t derive_seed(std::uint64_t parent, std::uint64_t stream) {
    std::uint64_t z = parent ^ (stream * 0x9e3779b97f4a7c15ull + 0x632be59bd9b4e019ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return (z ^ (z >> 31)) | 1;
}

constexpr std::uint64_t derive_seed(std::uint64_t parent, SeedStream stream) {
    return derive_seed(parent, static_cast<std::uint64_t>(stream));
}

}  // namespace plansim::sim
