#include "render/mission_recorder.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "render/camera.hpp"
#include "render/end_card.hpp"
#include "render/gl_context.hpp"
#include "render/hud.hpp"
#include "render/snapshot.hpp"

namespace plansim::render {
namespace {

// Frame and snapshot times are compared with this slack, so a loop stepping
// exactly onto a frame time (0.1 s steps summed up) is not a step late.
constexpr double kTimeSlack = 1e-9;

void validate(const RecorderOptions& o) {
    if (!(o.fps > 0) || o.fps > 240) throw std::invalid_argument("recorder fps must be in (0, 240]");
    if (!(o.playback_speed > 0)) throw std::invalid_argument("recorder playback_speed must be positive");
    if (o.snapshot_every_s < 0) throw std::invalid_argument("recorder snapshot_every_s must not be negative");
    if (!(o.end_card_s >= 0)) throw std::invalid_argument("recorder end_card_s must not be negative");
    if (o.snapshot_every_s > 0 && o.snapshot_dir.empty())
        throw std::invalid_argument("recorder snapshot_every_s needs a snapshot_dir");
}

}  // namespace

struct MissionRecorder::Observed {
    double sim_time = 0;
    FrameState frame;
    HudState hud;
};

struct MissionRecorder::RenderJob {
    Observed state;
    int video_frames = 0;  // the same image this many times: the state held over several frame times
    std::optional<SnapshotRecord> snapshot;
    std::shared_ptr<std::promise<void>> written;
    std::optional<EndCard> end_card;  // drawn over the frame instead of the HUD
};

struct MissionRecorder::EncodeJob {
    cv::Mat image;
    int video_frames = 0;
    std::optional<SnapshotRecord> snapshot;
    std::shared_ptr<std::promise<void>> written;
};

MissionRecorder::MissionRecorder(SceneDescription scene, RecorderOptions options)
    : options_(std::move(options)),
      render_queue_(std::make_unique<BoundedQueue<RenderJob>>(options_.queue_frames)),
      encode_queue_(std::make_unique<BoundedQueue<EncodeJob>>(options_.queue_frames)) {
    validate(options_);
    const Camera camera_check(scene, options_.camera);  // names a bad camera here, not on the thread
    if (!options_.video.empty()) {
        VideoOptions video;
        video.width = options_.render.width;
        video.height = options_.render.height;
        video.fps = options_.fps;
        video.codec = options_.codec;
        video_ = std::make_unique<VideoWriter>(options_.video, video);
    }
    std::promise<void> ready;
    auto loaded = ready.get_future();
    render_thread_ = std::thread(&MissionRecorder::render_loop, this, std::move(scene), std::move(ready));
    encode_thread_ = std::thread(&MissionRecorder::encode_loop, this);
    try {
        loaded.get();
    } catch (...) {
        render_queue_->close();
        render_thread_.join();
        encode_thread_.join();
        throw;
    }
}

MissionRecorder::~MissionRecorder() {
    try {
        finish();
    } catch (...) {
        // A destructor cannot report it; finish() does for callers who ask.
    }
}

void MissionRecorder::observe(double sim_time, const FrameState& frame, const HudState& hud) {
    rethrow_failure();
    if (finished_) throw std::logic_error("MissionRecorder::observe after finish");
    if (!last_) {
        start_time_ = sim_time;
    } else if (sim_time < last_->sim_time) {
        throw std::invalid_argument("MissionRecorder::observe: sim time went backwards from " +
                                    std::to_string(last_->sim_time) + " to " + std::to_string(sim_time));
    }
    int frames = 0;
    if (video_) {
        const double step = options_.playback_speed / options_.fps;
        while (start_time_ + double(next_frame_) * step <= sim_time + kTimeSlack) {
            ++frames;
            ++next_frame_;
        }
    }
    std::optional<SnapshotRecord> periodic;
    const double every = options_.snapshot_every_s;
    if (every > 0 && start_time_ + double(next_periodic_snapshot_) * every <= sim_time + kTimeSlack) {
        periodic = next_snapshot(sim_time);
        while (start_time_ + double(next_periodic_snapshot_) * every <= sim_time + kTimeSlack)
            ++next_periodic_snapshot_;
    }
    if (!last_) last_ = std::make_unique<Observed>();
    *last_ = {sim_time, frame, hud};
    last_shown_ = frames > 0;
    if (frames > 0 || periodic) submit(sim_time, frame, hud, frames, periodic);
}

SnapshotRecord MissionRecorder::snapshot(double sim_time, const FrameState& frame, const HudState& hud) {
    rethrow_failure();
    if (finished_) throw std::logic_error("MissionRecorder::snapshot after finish");
    if (options_.snapshot_dir.empty())
        throw std::logic_error("MissionRecorder::snapshot: no snapshot_dir set");
    const SnapshotRecord record = next_snapshot(sim_time);
    auto written = std::make_shared<std::promise<void>>();
    auto done = written->get_future();
    submit(sim_time, frame, hud, 0, record, written);
    try {
        done.get();
    } catch (const std::future_error&) {
        rethrow_failure();  // the pipeline stopped before it got to the snapshot: say why
        throw;
    }
    return record;
}

double MissionRecorder::next_frame_time() const {
    if (!video_) return std::numeric_limits<double>::infinity();
    if (!last_) return -std::numeric_limits<double>::infinity();  // the first observation starts the video
    return start_time_ + double(next_frame_) * options_.playback_speed / options_.fps;
}

RecordingSummary MissionRecorder::finish(const std::optional<EndCard>& end_card) {
    if (!finished_) {
        finished_ = true;
        if (video_ && last_ && !last_shown_)
            submit(last_->sim_time, last_->frame, last_->hud, 1, std::nullopt);
        if (video_ && last_ && end_card)
            submit(last_->sim_time, last_->frame, last_->hud,
                   int(std::lround(options_.end_card_s * options_.fps)), std::nullopt, nullptr, end_card);
        render_queue_->close();
        render_thread_.join();
        encode_thread_.join();
        if (video_) {
            video_->close();
            summary_.video = video_->path();
            summary_.codec = video_->codec();
            summary_.frames = video_->frames();
            summary_.video_seconds = double(summary_.frames) / options_.fps;
        }
    }
    rethrow_failure();
    return summary_;
}

void MissionRecorder::submit(double sim_time, const FrameState& frame, const HudState& hud, int video_frames,
                             std::optional<SnapshotRecord> snapshot,
                             std::shared_ptr<std::promise<void>> written, std::optional<EndCard> end_card) {
    if (!render_queue_->push({{sim_time, frame, hud},
                              video_frames,
                              std::move(snapshot),
                              std::move(written),
                              std::move(end_card)}))
        rethrow_failure();
}

SnapshotRecord MissionRecorder::next_snapshot(double sim_time) {
    char name[32];
    std::snprintf(name, sizeof name, "snapshot_%04zu.png", summary_.snapshots.size());
    summary_.snapshots.push_back({options_.snapshot_dir / name, sim_time});
    return summary_.snapshots.back();
}

void MissionRecorder::render_loop(SceneDescription scene, std::promise<void> ready) {
    std::unique_ptr<GlContext> context;
    std::unique_ptr<SceneRenderer> renderer;
    std::unique_ptr<Camera> camera;
    try {
        context = std::make_unique<GlContext>();
        renderer = std::make_unique<SceneRenderer>(scene, options_.render);
        camera = std::make_unique<Camera>(scene, options_.camera, options_.hud ? hud_insets() : Insets{});
        ready.set_value();
    } catch (...) {
        ready.set_exception(std::current_exception());
        encode_queue_->close();
        return;
    }
    try {
        while (auto job = render_queue_->pop()) {
            cv::Mat image = renderer->render(job->state.frame, *camera);
            if (job->end_card)
                draw_end_card(image, *job->end_card);
            else if (options_.hud)
                draw_hud(image, job->state.sim_time, job->state.hud);
            if (!encode_queue_->push(
                    {std::move(image), job->video_frames, std::move(job->snapshot), std::move(job->written)}))
                break;
        }
    } catch (...) {
        fail(std::current_exception());
    }
    encode_queue_->close();
}

void MissionRecorder::encode_loop() {
    try {
        while (auto job = encode_queue_->pop()) {
            for (int i = 0; i < job->video_frames; ++i) video_->write(job->image);
            if (job->snapshot) write_png(job->snapshot->path, job->image);
            if (job->written) job->written->set_value();
        }
    } catch (...) {
        fail(std::current_exception());
    }
}

void MissionRecorder::fail(std::exception_ptr error) {
    {
        std::lock_guard lock(failure_mutex_);
        if (!failure_) failure_ = error;
    }
    render_queue_->close();
    encode_queue_->close();
}

void MissionRecorder::rethrow_failure() {
    std::lock_guard lock(failure_mutex_);
    if (failure_) std::rethrow_exception(failure_);
}

}  // namespace plansim::render
