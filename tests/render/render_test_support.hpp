#pragma once
// Shared by the render tests: the tests' own small world and scratch folders.

#include <unistd.h>

#include <filesystem>
#include <string>

namespace plansim::render::testing {

inline std::filesystem::path mini_world() {
    return std::filesystem::path(PLANSIM_SOURCE_DIR) / "tests/render/data/mini/world.json";
}

inline std::filesystem::path golden_dir() {
    return std::filesystem::path(PLANSIM_SOURCE_DIR) / "tests/render/golden";
}

// A fresh folder per test and process, so parallel ctest runs never share one.
inline std::filesystem::path scratch_dir(const std::string& name) {
    auto dir = std::filesystem::temp_directory_path() /
               ("plansim_render_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace plansim::render::testing
