// plansim-render: look at a world as the renderer draws it. A snapshot of the
// robot at a pose, or (--tour) of a scripted tour of the waypoints at a time,
// with the HUD; --video records the whole tour through the mission recorder.
#include <iostream>

#include <CLI/CLI.hpp>

#include "render/camera.hpp"
#include "render/demo_tour.hpp"
#include "render/gl_context.hpp"
#include "render/hud.hpp"
#include "render/mission_recorder.hpp"
#include "render/scene_renderer.hpp"
#include "render/snapshot.hpp"

namespace {

using namespace plansim::render;

struct Arguments {
    std::string world;
    std::string out = "snapshot.png";
    std::string video;
    std::vector<double> robot{0, 0, 0};
    bool tour = false;
    double at = 0;
    bool webm = false;
    RecorderOptions recorder;
};

void snapshot(const SceneDescription& scene, const Arguments& args) {
    GlContext context;
    SceneRenderer renderer(scene, args.recorder.render);
    const Camera camera(scene, args.recorder.camera,
                        args.recorder.hud && args.tour ? hud_insets() : Insets{});
    if (!args.tour) {
        FrameState frame;
        frame.robot = {args.robot[0], args.robot[1], args.robot[2]};
        write_png(args.out, renderer.render(frame, camera));
        return;
    }
    const DemoTour tour(scene);
    cv::Mat image = renderer.render(tour.frame(args.at), camera);
    if (args.recorder.hud) draw_hud(image, args.at, tour.hud(args.at, args.recorder.playback_speed));
    write_png(args.out, image);
}

void video(const SceneDescription& scene, Arguments args) {
    args.recorder.video = args.video;
    args.recorder.codec = args.webm ? VideoCodec::vp8_webm : VideoCodec::h264_mp4;
    const DemoTour tour(scene);
    MissionRecorder recorder(scene, args.recorder);
    const double step = 0.05;  // the sim step a mission loop would observe at
    for (long i = 0; i * step <= tour.duration() + 1e-9; ++i) {
        const double t = double(i) * step;
        recorder.observe(t, tour.frame(t), tour.hud(t, args.recorder.playback_speed));
    }
    const RecordingSummary summary = recorder.finish();
    std::cout << summary.video.string() << ": " << summary.frames << " frames, " << summary.video_seconds
              << " s\n";
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Render a plansim world: a snapshot, or a video of a scripted tour of its waypoints"};
    Arguments args;
    auto& r = args.recorder;
    app.add_option("world", args.world, "the world file (assets/worlds/<name>/world.json)")->required();
    app.add_option("-o,--out", args.out, "the snapshot PNG to write");
    app.add_option("--camera", r.camera, "overview, follow, or a camera of the world file");
    app.add_option("--width", r.render.width);
    app.add_option("--height", r.render.height);
    app.add_option("--msaa", r.render.msaa_samples, "antialiasing samples (0: none)");
    app.add_option("--robot", args.robot, "the robot's pose for a plain snapshot: x y yaw")->expected(3);
    app.add_flag("--tour", args.tour, "draw the scripted tour (with the HUD) instead of a robot at --robot");
    app.add_option("--at", args.at, "the tour's sim time for the snapshot");
    app.add_flag("!--no-hud", r.hud, "leave the HUD out");
    app.add_option("--video", args.video, "record the whole tour to this file (.mp4, or .webm with --webm)");
    app.add_flag("--webm", args.webm, "VP8 WebM instead of H.264 MP4");
    app.add_option("--fps", r.fps, "video frames per second");
    app.add_option("--speed", r.playback_speed, "playback speed: sim seconds per video second");
    CLI11_PARSE(app, argc, argv);
    try {
        const SceneDescription scene = load_scene_description(args.world);
        if (args.video.empty())
            snapshot(scene, args);
        else
            video(scene, args);
    } catch (const std::exception& e) {
        std::cerr << "plansim-render: " << e.what() << "\n";
        return 1;
    }
}
