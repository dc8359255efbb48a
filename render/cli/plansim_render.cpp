// plansim-render: a snapshot of a world from its world.json, so a person (and
// the tests) can look at what the renderer draws.
#include <iostream>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "render/scene_renderer.hpp"

int main(int argc, char** argv) {
  using namespace plansim::render;
  CLI::App app{"Render a snapshot of a plansim world"};
  std::string world, out = "snapshot.png", camera_name = "overview";
  RenderOptions options;
  std::vector<double> robot{0, 0, 0};
  app.add_option("world", world, "the world file (assets/worlds/<name>/world.json)")->required();
  app.add_option("-o,--out", out, "the PNG to write");
  app.add_option("--camera", camera_name, "overview, follow, or a camera of the world file");
  app.add_option("--width", options.width);
  app.add_option("--height", options.height);
  app.add_option("--robot", robot, "the robot's pose: x y yaw")->expected(3);
  CLI11_PARSE(app, argc, argv);
  try {
    const SceneDescription scene = load_scene_description(world);
    GlContext context;
    SceneRenderer renderer(scene, options);
    FrameState frame;
    frame.robot = {robot[0], robot[1], robot[2]};
    const cv::Mat image = renderer.render(frame, Camera(scene, camera_name));
    if (!cv::imwrite(out, image)) throw std::runtime_error(out + ": cannot write");
  } catch (const std::exception& e) {
    std::cerr << "plansim-render: " << e.what() << "\n";
    return 1;
  }
}
