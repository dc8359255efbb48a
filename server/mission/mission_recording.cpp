#include "server/mission/mission_recording.hpp"

namespace plansim::mission {
namespace {

constexpr std::size_t kShownChanges = 6;  // the HUD's knowledge-base panel

render::Vec2 to_render(const sim::Vec2& p) { return {p.x, p.y}; }

render::FrameState frame_of(const sim::WorldSnapshot& w) {
    render::FrameState f;
    f.sim_time = w.time;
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
    return f;
}

}  // namespace

MissionRecording::MissionRecording(const RenderSpec& spec, const std::filesystem::path& world_file,
                                   const std::filesystem::path& artifact_dir)
    : playback_speed_(spec.playback_speed) {
    render::RecorderOptions options;
    options.render.width = spec.width;
    options.render.height = spec.height;
    options.camera = spec.camera;
    options.fps = spec.fps;
    options.playback_speed = spec.playback_speed;
    if (spec.video) options.video = artifact_dir / "mission.mp4";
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
    if (e.type == "replan") replans_.push_back(e.sim_time);
    if (e.type == "fact_added" || e.type == "fact_removed") {
        kb_changes_.push_back((e.type == "fact_added" ? "+ " : "- ") + e.data.value("fact", std::string()));
        if (kb_changes_.size() > kShownChanges) kb_changes_.pop_front();
    }
    if (e.data.contains("details") && e.data["details"].contains("said"))
        caption_ = {e.data["details"].value("said", ""), e.data["details"].value("heard", "")};
}

void MissionRecording::set_timeline(std::vector<render::TimelineItem> timeline, std::string current_action,
                                    double progress) {
    std::lock_guard lock(mutex_);
    timeline_ = std::move(timeline);
    action_ = std::move(current_action);
    progress_ = progress;
}

render::HudState MissionRecording::hud() const {
    std::lock_guard lock(mutex_);
    render::HudState h;
    h.playback_speed = playback_speed_;
    h.status = status_;
    h.action = action_;
    h.action_progress = progress_;
    h.timeline = timeline_;
    h.replans = replans_;
    h.kb_changes.assign(kb_changes_.begin(), kb_changes_.end());
    h.caption = caption_;
    return h;
}

void MissionRecording::observe(const sim::WorldSnapshot& world) {
    recorder_->observe(world.time, frame_of(world), hud());
}

render::SnapshotRecord MissionRecording::snapshot(const sim::WorldSnapshot& world) {
    return recorder_->snapshot(world.time, frame_of(world), hud());
}

render::RecordingSummary MissionRecording::finish() { return recorder_->finish(); }

}  // namespace plansim::mission
