#pragma once
// What the mission loop talks to: it calls observe() with the world and the
// mission as they are, every sim step or at its own rate; the recorder picks
// the states that become video frames (fps and playback speed) and periodic
// snapshots, renders them on its own thread (one GL context) and encodes them
// on another, connected by a bounded queue. finish() closes the video.
// One mission thread calls it; the recorder owns its two threads.

#include <exception>
#include <filesystem>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "render/bounded_queue.hpp"
#include "render/frame_state.hpp"
#include "render/scene_description.hpp"
#include "render/scene_renderer.hpp"
#include "render/video_writer.hpp"

namespace plansim::render {

struct RecorderOptions {
    // Frame size and antialiasing: 4x MSAA, which costs little as a frame
    // resolves only the pixels of what moves (SceneRenderer); 0 for none.
    RenderOptions render{640, 480, 4};
    std::string camera = "overview";  // overview, follow, or a camera of the world
    bool hud = true;
    double fps = 10;              // video frames per second
    double playback_speed = 4;    // sim seconds per video second
    std::filesystem::path video;  // empty: no video; the extension follows the codec
    VideoCodec codec = VideoCodec::h264_mp4;
    std::filesystem::path snapshot_dir;  // where snapshot_NNNN.png files go
    double snapshot_every_s =
        0;  // sim seconds between periodic snapshots (on disk once finish() returns); 0: on request only
    std::size_t queue_frames = 8;  // frames in flight between the threads
    double end_card_s = 2.5;       // video seconds the end card is shown, when finish() is given one
};

struct SnapshotRecord {
    std::filesystem::path path;
    double sim_time = 0;
};

struct RecordingSummary {
    std::filesystem::path video;  // empty when no video was asked for
    VideoCodec codec = VideoCodec::h264_mp4;
    long frames = 0;
    double video_seconds = 0;
    std::vector<SnapshotRecord> snapshots;
};

class MissionRecorder {
public:
    // Validates the options (camera name, sizes, rates: std::invalid_argument),
    // opens the video and loads the scene on the render thread (mesh or codec
    // failures: std::runtime_error), before returning.
    MissionRecorder(SceneDescription scene, RecorderOptions options);
    ~MissionRecorder();
    MissionRecorder(const MissionRecorder&) = delete;
    MissionRecorder& operator=(const MissionRecorder&) = delete;

    // Sim time must not go backwards. Blocks when the pipeline is full. An
    // error of the render or encoder thread is rethrown here.
    void observe(double sim_time, const FrameState& frame, const HudState& hud);
    // A PNG of this state now (into snapshot_dir), written before it returns.
    SnapshotRecord snapshot(double sim_time, const FrameState& frame, const HudState& hud);
    // The sim time of the next video frame: observe() at any time before it
    // adds no frame. Infinity when there is no video.
    double next_frame_time() const;
    // Renders the last observed state if the video has not shown it, then
    // `end_card` over it for end_card_s, closes the video and stops the
    // threads. Idempotent.
    RecordingSummary finish(const std::optional<EndCard>& end_card = std::nullopt);

private:
    struct RenderJob;
    struct EncodeJob;
    struct Observed;

    void render_loop(SceneDescription scene, std::promise<void> ready);
    void encode_loop();
    void submit(double sim_time, const FrameState& frame, const HudState& hud, int video_frames,
                std::optional<SnapshotRecord> snapshot, std::shared_ptr<std::promise<void>> written = nullptr,
                std::optional<EndCard> end_card = std::nullopt);
    SnapshotRecord next_snapshot(double sim_time);
    void fail(std::exception_ptr error);
    void rethrow_failure();

    RecorderOptions options_;
    std::unique_ptr<VideoWriter> video_;
    std::unique_ptr<BoundedQueue<RenderJob>> render_queue_;
    std::unique_ptr<BoundedQueue<EncodeJob>> encode_queue_;
    std::thread render_thread_;
    std::thread encode_thread_;

    // The caller's side: which frame and snapshot come next.
    std::unique_ptr<Observed> last_;
    double start_time_ = 0;
    long next_frame_ = 0;
    long next_periodic_snapshot_ = 0;
    bool last_shown_ = true;
    bool finished_ = false;
    RecordingSummary summary_;

    std::mutex failure_mutex_;
    std::exception_ptr failure_;
};

}  // namespace plansim::render
