#include "server/mission/mission_recording.hpp"

#include <algorithm>

namespace plansim::mission {
namespace {

constexpr std::size_t kShownChanges = 6;  // the HUD's knowledge-base panel
// Sim seconds a subtitle stays after its notification ends, and a fault's
// notice after it happened: long enough to read at x4, gone before the next.
constexpr double kCaptionLinger = 4;
constexpr double kNoticeLinger = 12;

render::Vec2 to_render(const sim::Vec2& p) { return {p.x, p.y}; }

render::KbSource source_of(const std::string& source) {
    if (source == "exogenous") return render::KbSource::exogenous;
    if (source.starts_with("sensor")) return render::KbSource::sensed;
    return render::KbSource::plan;
}

// "fault1 kidnap: robot moved from (1, 2) to (3, 4)" -> "kidnap: robot moved ...": the
// fault's id means nothing to a viewer.
std::string notice_of(const std::string& detail) {
    const auto space = detail.find(' ');
    return space == std::string::npos ? detail : detail.substr(space + 1);
}

}  // namespace

MissionRecording::MissionRecording(const RenderSpec& spec, const std::filesystem::path& world_file,
                                   const std::filesystem::path& artifact_dir)
    : playback_speed_(spec.playback_speed) {
    render::RecorderOptions options;
    options.render.width = spec.width;
    options.render.height = spec.height;
    options.render.msaa_samples = spec.antialiasing ? 4 : 0;
    options.camera = spec.camera;
    options.fps = spec.fps;
    options.playback_speed = spec.playback_speed;
    if (spec.video.value_or(true)) options.video = artifact_dir / "mission.mp4";
    options.snapshot_dir = artifact_dir / "snapshots";
    options.snapshot_every_s = spec.snapshot_every_s;
    std::filesystem::create_directories(options.snapshot_dir);
    try {
        recorder_ =
            std::make_unique<render::MissionRecorder>(render::load_scene_description(world_file), options);
    } catch (const std::invalid_argument& e) {
        throw SpecError("render", e.what());
    }
}

void MissionRecording::on_event(const MissionEvent& e) {
    std::lock_guard lock(mutex_);
    if (e.type == "status_changed") status_ = e.data.value("to", status_);
    if (e.type == "replan") replans_.push_back({e.sim_time, e.data.value("cause", std::string())});
    if (e.type == "fact_added" || e.type == "fact_removed") note_kb_change(e);
    if (e.type == "sim_fault_applied")
        notices_.push_back({e.sim_time, notice_of(e.data.value("detail", ""))});
}

// The pose sensor rewrites robot_at at every waypoint it passes: only its
// latest change is kept, so the panel shows what the plan and the world did.
void MissionRecording::note_kb_change(const MissionEvent& e) {
    const render::KbChange change{e.data.value("fact", std::string()), e.type == "fact_added",
                                  source_of(e.data.value("source", std::string()))};
    if (change.source == render::KbSource::sensed)
        std::erase_if(kb_changes_,
                      [](const render::KbChange& c) { return c.source == render::KbSource::sensed; });
    kb_changes_.push_back(change);
    if (kb_changes_.size() > kShownChanges) kb_changes_.pop_front();
}

void MissionRecording::on_spoken(const SpokenNotification& notification) {
    std::lock_guard lock(mutex_);
    notification_ = notification;
}

void MissionRecording::set_timeline(std::vector<render::TimelineItem> timeline,
                                    std::optional<CurrentAction> action) {
    std::lock_guard lock(mutex_);
    timeline_ = std::move(timeline);
    action_ = std::move(action);
}

render::HudState MissionRecording::hud(double t) const {
    std::lock_guard lock(mutex_);
    render::HudState h;
    h.playback_speed = playback_speed_;
    h.status = status_;
    if (action_) {
        h.action = action_->label;
        h.action_progress = action_->end > action_->start
                                ? std::clamp((t - action_->start) / (action_->end - action_->start), 0.0, 1.0)
                                : 1.0;
    }
    h.timeline = timeline_;
    h.replans = replans_;
    h.kb_changes.assign(kb_changes_.begin(), kb_changes_.end());
    if (const auto& n = notification_; n && t <= n->end + kCaptionLinger) {
        const double heard_at = n->start + n->spoken_s;
        h.caption.said = n->said;
        h.caption.spoken = n->spoken_s > 0 ? std::clamp((t - n->start) / n->spoken_s, 0.0, 1.0) : 1.0;
        if (t >= heard_at) {
            h.caption.heard = n->heard;
            h.caption.check = n->matched ? render::SpeechCheck::passed : render::SpeechCheck::failed;
        }
    }
    for (const Notice& notice : notices_)
        if (t >= notice.time && t <= notice.time + kNoticeLinger) h.notices.push_back(notice.text);
    return h;
}

render::FrameState MissionRecording::frame_at(const sim::WorldSnapshot& w,
                                              const std::vector<sim::ActiveFault>& faults, double t) const {
    render::FrameState f;
    f.sim_time = t;
    f.robot = {w.robot.x, w.robot.y, w.robot.yaw};
    f.left_wheel_angle = w.left_wheel_angle;
    f.right_wheel_angle = w.right_wheel_angle;
    for (const auto& p : w.planned_path) f.planned_path.push_back(to_render(p));
    for (const auto& p : w.trail) f.trail.push_back(to_render(p));
    for (const sim::ObstacleBox& b : w.obstacles)
        if (b.kind == "obstacle")
            f.obstacles.push_back({{b.pose.x, b.pose.y}, {b.length, b.width, b.height}, b.pose.yaw});
    f.closed_doors = w.closed_doors;
    f.blocked_corridors = w.blocked_corridors;
    for (const sim::ActiveFault& fault : faults) {
        if (fault.spec.type == sim::FaultType::motor)
            f.weak_wheels.push_back({fault.spec.wheel == "left", fault.spec.factor});
        if (fault.spec.type == sim::FaultType::noise)
            f.noisy_rooms.push_back(
                {fault.spec.room.empty() ? fault.spec.waypoint : fault.spec.room, fault.spec.snr_db});
    }
    std::lock_guard lock(mutex_);
    if (const auto& n = notification_; n && t >= n->start && t < n->start + n->spoken_s)
        f.speech_progress = (t - n->start) / n->spoken_s;
    return f;
}

void MissionRecording::observe(const sim::WorldSnapshot& world, const std::vector<sim::ActiveFault>& faults) {
    last_world_ = world;
    last_faults_ = faults;
    recorder_->observe(world.time, frame_at(world, faults, world.time), hud(world.time));
}

void MissionRecording::hold_until(double until) {
    if (!last_world_) return;
    for (double t = recorder_->next_frame_time(); t < until; t = recorder_->next_frame_time())
        recorder_->observe(t, frame_at(*last_world_, last_faults_, t), hud(t));
}

render::SnapshotRecord MissionRecording::snapshot(const sim::WorldSnapshot& world,
                                                  const std::vector<sim::ActiveFault>& faults) {
    return recorder_->snapshot(world.time, frame_at(world, faults, world.time), hud(world.time));
}

render::RecordingSummary MissionRecording::finish(std::optional<render::EndCard> outcome) {
    if (outcome) {
        std::lock_guard lock(mutex_);
        outcome->replans = replans_;
    }
    return recorder_->finish(outcome);
}

}  // namespace plansim::mission
