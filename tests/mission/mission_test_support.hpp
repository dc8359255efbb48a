// Shared by the mission tests: a sink that keeps what it is told, and paths.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/mission/events.hpp"

namespace plansim::mission::testing {

class RecordingSink : public EventSink {
public:
    // Called on each event, on the thread that caused it.
    std::function<void(const MissionEvent&)> on_each;

    void on_event(const MissionEvent& e) override {
        {
            std::lock_guard lock(mutex_);
            events_.push_back(e);
        }
        if (on_each) on_each(e);
    }
    std::vector<MissionEvent> events() const {
        std::lock_guard lock(mutex_);
        return events_;
    }
    std::vector<MissionEvent> of_type(const std::string& type) const {
        std::vector<MissionEvent> out;
        for (const auto& e : events())
            if (e.type == type) out.push_back(e);
        return out;
    }

private:
    mutable std::mutex mutex_;
    std::vector<MissionEvent> events_;
};

inline std::filesystem::path test_world(const std::string& name) {
    return std::filesystem::path(PLANSIM_SOURCE_DIR) / "tests/mission/worlds" / name;
}

inline std::filesystem::path artifact_dir(const std::string& test) {
    const auto dir = std::filesystem::path(PLANSIM_BINARY_DIR) / "test-artifacts/mission" / test;
    std::filesystem::remove_all(dir);
    return dir;
}

// A world folder made for one test: `world` is its world.json; relative
// "domain"/"problem" paths are taken from the source tree's root.
inline std::filesystem::path make_world(const std::string& name, nlohmann::json world) {
    const auto dir = std::filesystem::path(PLANSIM_BINARY_DIR) / "test-worlds" / name;
    std::filesystem::create_directories(dir);
    for (const char* key : {"domain", "problem"})
        if (world.contains(key))
            world[key] = (std::filesystem::path(PLANSIM_SOURCE_DIR) / world[key].get<std::string>()).string();
    std::ofstream(dir / "world.json") << world.dump(2);
    return dir;
}

inline std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

}  // namespace plansim::mission::testing
