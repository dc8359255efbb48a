// plansim-bench-render: frames per second of the render/ pipeline on this
// machine, for the scripted tour of a world (the campus by default):
//   render   SceneRenderer::render + draw_hud, one thread
//   encode   VideoWriter::write of rendered frames (H.264 MP4, VP8 WebM)
//   serial   render then encode, one frame after the other, one thread
//   pipeline MissionRecorder: render thread -> bounded queue -> encoder thread,
//            one frame per observe(), finish() included
// Each figure is the median of --runs runs. Run: cmake --build BUILD --target bench-render
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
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

// Frames per second of `frames` frames done by `run`, median over `runs`.
double fps_of(int runs, int frames, const std::function<void()>& run) {
  std::vector<double> rates;
  for (int i = 0; i < runs; ++i) {
    const auto start = Clock::now();
    run();
    rates.push_back(frames / std::chrono::duration<double>(Clock::now() - start).count());
  }
  return median(rates);
}

struct Figures {
  double render, encode_h264, encode_vp8, serial, pipeline;
};

Figures measure(const SceneDescription& scene, int width, int height, int frames, int runs,
                const std::filesystem::path& dir) {
  const DemoTour tour(scene);
  const double speed = tour.duration() / (frames / 30.0);  // the whole tour in `frames` frames at 30 fps
  auto time_of = [&](int i) { return tour.duration() * i / frames; };
  Figures f{};
  std::vector<cv::Mat> rendered;
  {
    GlContext context;
    SceneRenderer renderer(scene, {width, height, 4});
    const Camera camera(scene, "overview", hud_insets());
    auto render_one = [&](int i) {
      cv::Mat image = renderer.render(tour.frame(time_of(i)), camera);
      draw_hud(image, time_of(i), tour.hud(time_of(i), speed));
      return image;
    };
    render_one(0);  // warm-up: shader compilation, first allocations
    f.render = fps_of(runs, frames, [&] {
      rendered.clear();
      for (int i = 0; i < frames; ++i) rendered.push_back(render_one(i));
    });
    VideoOptions video{width, height, 30, VideoCodec::h264_mp4, false};
    f.serial = fps_of(runs, frames, [&] {
      VideoWriter writer(dir / "serial.mp4", video);
      for (int i = 0; i < frames; ++i) writer.write(render_one(i));
      writer.close();
    });
  }
  for (auto codec : {VideoCodec::h264_mp4, VideoCodec::vp8_webm}) {
    const double rate = fps_of(runs, frames, [&] {
      VideoWriter writer(dir / "encode.video", {width, height, 30, codec, false});
      for (const auto& image : rendered) writer.write(image);
      writer.close();
    });
    (codec == VideoCodec::h264_mp4 ? f.encode_h264 : f.encode_vp8) = rate;
  }
  f.pipeline = fps_of(runs, frames, [&] {
    RecorderOptions options;
    options.render = {width, height, 4};
    options.fps = 30;
    options.playback_speed = speed;
    options.video = dir / "pipeline.mp4";
    MissionRecorder recorder(scene, options);
    for (int i = 0; i < frames; ++i) recorder.observe(time_of(i), tour.frame(time_of(i)), tour.hud(time_of(i), speed));
    recorder.finish();
  });
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Frames per second of rendering, encoding and both"};
  std::string world = std::string(PLANSIM_SOURCE_DIR) + "/assets/worlds/campus/world.json";
  int frames = 150, runs = 3;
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
      std::printf("# %s, %s; %s, %d frames, median of %d runs, frames/s\n", context.renderer().c_str(),
                  context.version().c_str(), world.c_str(), frames, runs);
    }
    std::printf("%-10s %8s %12s %11s %8s %9s %16s\n", "size", "render", "encode_h264", "encode_vp8", "serial",
                "pipeline", "pipeline/serial");
    for (auto [w, h] : {std::pair{640, 480}, std::pair{1280, 720}}) {
      const Figures f = measure(scene, w, h, frames, runs, dir);
      std::printf("%4dx%-5d %8.1f %12.1f %11.1f %8.1f %9.1f %16.2f\n", w, h, f.render, f.encode_h264, f.encode_vp8,
                  f.serial, f.pipeline, f.pipeline / f.serial);
      std::fflush(stdout);
    }
    std::filesystem::remove_all(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plansim-bench-render: %s\n", e.what());
    return 1;
  }
}
