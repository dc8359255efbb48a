// The render hook: what the mission shows of itself. Each loop iteration the
// recording is told the world (sim/'s snapshot) and the mission's progress;
// render/'s MissionRecorder turns that into video frames and PNG snapshots
// at the mission's RenderSpec (fps and playback speed in sim time).
#pragma once

#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "render/mission_recorder.hpp"
#include "server/mission/events.hpp"
#include "server/mission/mission_spec.hpp"
#include "sim/simulation.hpp"

namespace plansim::mission {

class MissionRecording {
public:
    // Throws SpecError naming the render field that does not fit (an unknown camera, a size).
    MissionRecording(const RenderSpec& spec, const std::filesystem::path& world_file,
                     const std::filesystem::path& artifact_dir);

    // Keeps the HUD's status, knowledge-base changes, re-plans and captions current.
    void on_event(const MissionEvent& event);
    void set_timeline(std::vector<render::TimelineItem> timeline, std::string current_action,
                      double progress);

    void observe(const sim::WorldSnapshot& world);
    render::SnapshotRecord snapshot(const sim::WorldSnapshot& world);
    render::RecordingSummary finish();

private:
    render::HudState hud() const;

    double playback_speed_;
    std::unique_ptr<render::MissionRecorder> recorder_;
    // Guards the HUD's state: events also come from HTTP threads (exogenous updates).
    mutable std::mutex mutex_;
    std::string status_ = "queued";
    std::deque<std::string> kb_changes_;
    std::vector<double> replans_;
    render::Caption caption_;
    std::vector<render::TimelineItem> timeline_;
    std::string action_;
    double progress_ = 0;
};

}  // namespace plansim::mission
