// The campus world, loaded once per test executable.
#pragma once

#include <filesystem>
#include <memory>

#include "sim/simulation.hpp"

namespace plansim::sim::testing {

inline std::filesystem::path campus_file() {
    return std::filesystem::path(PLANSIM_SOURCE_DIR) / "assets/worlds/campus/world.json";
}

inline std::shared_ptr<const World> campus() {
    static const auto world = World::load(campus_file());
    return world;
}

}  // namespace plansim::sim::testing
