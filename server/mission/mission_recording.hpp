// The render hook: what the mission shows of itself. Each loop iteration the
// recording is told the world (sim/'s snapshot) and the mission's progress;
// render/'s MissionRecorder turns that into video frames and PNG snapshots
// at the mission's RenderSpec (fps and playback speed in sim time).
#pragma once

#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "render/mission_recorder.hpp"
#include "server/mission/events.hpp"
#include "server/mission/mission_spec.hpp"
#include "server/mission/physical_controllers.hpp"
#include "sim/simulation.hpp"

namespace plansim::mission {

// The running action as the top bar shows it.
struct CurrentAction {
    std::string label;
    double start = 0, end = 0;  // sim seconds: its progress at t is (t - start) / (end - start)
};

class MissionRecording {
public:
    // Throws SpecError naming the render field that does not fit (an unknown camera, a size).
    MissionRecording(const RenderSpec& spec, const std::filesystem::path& world_file,
                     const std::filesystem::path& artifact_dir);

    // Keeps the HUD's status, knowledge-base changes, re-plans and fault notices current.
    void on_event(const MissionEvent& event);
    // The notification being spoken: its subtitle follows the sim clock from here.
    void on_spoken(const SpokenNotification& notification);
    void set_timeline(std::vector<render::TimelineItem> timeline, std::optional<CurrentAction> action);

    // `faults`: the simulation's active faults (a weak wheel, a noisy room are drawn).
    void observe(const sim::WorldSnapshot& world, const std::vector<sim::ActiveFault>& faults);
    // The loop is about to move the clock to `until` in one step (nothing
    // moves meanwhile: the robot is speaking): the frames due before it show
    // the world as last observed, with the clock, the action's progress and
    // the subtitle moving on, so the video does not freeze.
    void hold_until(double until);
    render::SnapshotRecord snapshot(const sim::WorldSnapshot& world,
                                    const std::vector<sim::ActiveFault>& faults);
    // `outcome`: the end card's status, reason, goals and duration (the
    // recording adds the re-plans it saw); none when the video stops early (the
    // artifact quota) and the mission goes on.
    render::RecordingSummary finish(std::optional<render::EndCard> outcome);

private:
    render::HudState hud(double sim_time) const;
    struct Notice {
        double time = 0;
        std::string text;
    };
    render::FrameState frame_at(const sim::WorldSnapshot& world, const std::vector<sim::ActiveFault>& faults,
                                double sim_time) const;
    void note_kb_change(const MissionEvent& event);

    double playback_speed_;
    std::unique_ptr<render::MissionRecorder> recorder_;
    std::optional<sim::WorldSnapshot> last_world_;
    std::vector<sim::ActiveFault> last_faults_;
    // Guards the HUD's state: events also come from HTTP threads (exogenous updates).
    mutable std::mutex mutex_;
    std::string status_ = "queued";
    std::deque<render::KbChange> kb_changes_;
    std::vector<render::Replan> replans_;
    std::vector<Notice> notices_;  // faults as they happened
    std::optional<SpokenNotification> notification_;
    std::vector<render::TimelineItem> timeline_;
    std::optional<CurrentAction> action_;
};

}  // namespace plansim::mission
