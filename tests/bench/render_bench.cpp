// plansim-bench-render: frames per second of the render/ pipeline on this
// machine, for the scripted tour of a world (the campus by default):
//   render   SceneRenderer::render + draw_hud, one thread
//   encode   VideoWriter::write of rendered frames (H.264 MP4, VP8 WebM)
//   serial   render then encode, one frame after the other, one thread
//   pipeline MissionRecorder: render thread -> bounded queue -> encoder thread,
//            one frame per observe(), first observe() to finish()
// Each figure is the median of --runs runs: frames/s by the wall clock, and
// the process's CPU milliseconds per frame (all threads, llvmpipe's included),
// which a shared machine's load changes far less. On C idle cores a stage
// can go no faster than C * 1000 / (CPU ms per frame) frames/s.
// Run: cmake --build BUILD --target bench-render
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "render/demo_tour.hpp"
#include "render/gl_context.hpp"
#include "render/hud.hpp"
#include "render/mission_recorder.hpp"
#include "render/scene_renderer.hpp"
#include "render/video_writer.hpp"

namespace {

using namespace plansim::render;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    return values[values.size() / 2];
}

double cpu_ms() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) / 1e6;
}

struct Rate {
    double fps = 0;
    double cpu_ms_per_frame = 0;
};

// `frames` frames done by `run`, medians over `runs`.
Rate rate_of(int runs, int frames, const std::function<void()>& run) {
    std::vector<double> rates, cpu;
    for (int i = 0; i < runs; ++i) {
        const auto start = Clock::now();
        const double cpu_start = cpu_ms();
        run();
        rates.push_back(frames / std::chrono::duration<double>(Clock::now() - start).count());
        cpu.push_back((cpu_ms() - cpu_start) / frames);
    }
    return {median(rates), median(cpu)};
}

struct Figures {
    Rate render, encode_h264, encode_vp8, serial, pipeline;
};

std::string load_average() {
    std::ifstream in("/proc/loadavg");
    std::string one;
    in >> one;
    return one.empty() ? "?" : one;
}

Figures measure(const SceneDescription& scene, int width, int height, int msaa, int frames, int runs,
                const std::filesystem::path& dir) {
    const DemoTour tour(scene);
    const double speed = tour.duration() / (frames / 30.0);  // the whole tour in `frames` frames at 30 fps
    auto time_of = [&](int i) { return tour.duration() * i / frames; };
    Figures f{};
    std::vector<cv::Mat> rendered;
    {
        GlContext context;
        SceneRenderer renderer(scene, {width, height, msaa});
        const Camera camera(scene, "overview", hud_insets());
        auto render_one = [&](int i) {
            cv::Mat image = renderer.render(tour.frame(time_of(i)), camera);
            draw_hud(image, time_of(i), tour.hud(time_of(i), speed));
            return image;
        };
        render_one(0);  // warm-up: shader compilation, first allocations
        f.render = rate_of(runs, frames, [&] {
            rendered.clear();
            for (int i = 0; i < frames; ++i) rendered.push_back(render_one(i));
        });
        VideoOptions video{width, height, 30, VideoCodec::h264_mp4, false};
        f.serial = rate_of(runs, frames, [&] {
            VideoWriter writer(dir / "serial.mp4", video);
            for (int i = 0; i < frames; ++i) writer.write(render_one(i));
            writer.close();
        });
    }
    for (auto codec : {VideoCodec::h264_mp4, VideoCodec::vp8_webm}) {
        const Rate rate = rate_of(runs, frames, [&] {
            VideoWriter writer(dir / "encode.video", {width, height, 30, codec, false});
            for (const auto& image : rendered) writer.write(image);
            writer.close();
        });
        (codec == VideoCodec::h264_mp4 ? f.encode_h264 : f.encode_vp8) = rate;
    }
    // Timed from the first observe() to finish(): the recorder's start-up
    // (context, meshes, shaders, codec) happens once per mission, not per frame.
    std::vector<double> rates, cpu;
    for (int run = 0; run < runs; ++run) {
        RecorderOptions options;
        options.render = {width, height, msaa};
        options.fps = 30;
        options.playback_speed = speed;
        options.video = dir / "pipeline.mp4";
        MissionRecorder recorder(scene, options);
        const auto start = Clock::now();
        const double cpu_start = cpu_ms();
        for (int i = 0; i < frames; ++i)
            recorder.observe(time_of(i), tour.frame(time_of(i)), tour.hud(time_of(i), speed));
        recorder.finish();
        rates.push_back(frames / std::chrono::duration<double>(Clock::now() - start).count());
        cpu.push_back((cpu_ms() - cpu_start) / frames);
    }
    f.pipeline = {median(rates), median(cpu)};
    return f;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Frames per second of rendering, encoding and both"};
    std::string world = std::string(PLANSIM_SOURCE_DIR) + "/assets/worlds/campus/world.json";
    int frames = 120, runs = 3;
    app.add_option("--world", world, "the world file to render");
    app.add_option("--frames", frames, "frames per run");
    app.add_option("--runs", runs, "runs per figure (the median is printed)");
    CLI11_PARSE(app, argc, argv);
    try {
        const SceneDescription scene = load_scene_description(world);
        const auto dir = std::filesystem::temp_directory_path() / "plansim_bench_render";
        std::filesystem::create_directories(dir);
        {
            GlContext context;
            std::printf(
                "# %s, %s; %s; %d frames, median of %d runs; %u hardware threads, load average %s at start\n",
                context.renderer().c_str(), context.version().c_str(), world.c_str(), frames, runs,
                std::thread::hardware_concurrency(), load_average().c_str());
        }
        std::printf("# frames/s by the wall clock (CPU ms per frame)\n");
        std::printf("%-9s %4s %15s %15s %15s %15s %15s %9s\n", "size", "msaa", "render+hud", "encode_h264",
                    "encode_vp8", "serial", "pipeline", "pipe/ser");
        auto cell = [](const Rate& r) {
            char text[32];
            std::snprintf(text, sizeof text, "%6.1f (%5.1f)", r.fps, r.cpu_ms_per_frame);
            return std::string(text);
        };
        struct Size {
            int width, height, msaa;
        };
        for (auto [w, h, msaa] : {Size{640, 480, 4}, Size{1280, 720, 4}, Size{640, 480, 0}}) {
            const Figures f = measure(scene, w, h, msaa, frames, runs, dir);
            std::printf("%4dx%-4d %4s %15s %15s %15s %15s %15s %9.2f\n", w, h, msaa ? "4x" : "none",
                        cell(f.render).c_str(), cell(f.encode_h264).c_str(), cell(f.encode_vp8).c_str(),
                        cell(f.serial).c_str(), cell(f.pipeline).c_str(), f.pipeline.fps / f.serial.fps);
            std::fflush(stdout);
        }
        std::printf("# load average %s at the end\n", load_average().c_str());
        std::filesystem::remove_all(dir);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "plansim-bench-render: %s\n", e.what());
        return 1;
    }
}
