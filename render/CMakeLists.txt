# plansim_render: offscreen OpenGL (OSMesa alone, never libGL), the HUD and
# video with OpenCV, campus meshes with assimp. See README.md.
find_package(glm REQUIRED)

add_library(plansim_render STATIC
  camera.cpp
  demo_tour.cpp
  end_card.cpp
  gl_context.cpp
  hud.cpp
  line_of_sight.cpp
  mesh_file.cpp
  mission_recorder.cpp
  scene_description.cpp
  scene_renderer.cpp
  snapshot.cpp
  text.cpp
  triangle_batch.cpp
  video_writer.cpp)
target_link_libraries(plansim_render
  PUBLIC plansim::opencv glm::glm Threads::Threads
  PRIVATE plansim::osmesa plansim::assimp nlohmann_json::nlohmann_json)

add_executable(plansim-render cli/plansim_render.cpp)
target_link_libraries(plansim-render PRIVATE plansim_render CLI11::CLI11)
