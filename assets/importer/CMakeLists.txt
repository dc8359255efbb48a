# plansim-world import: world folders from ROS map_server maps and ROSPlan
# waypoints (issue 16). plansim_world_import is the library the CLI (and, later,
# the server's POST /worlds) share.
add_library(plansim_world_import STATIC map_file.cpp world_import.cpp)
target_include_directories(plansim_world_import PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(plansim_world_import PRIVATE PLANSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(plansim_world_import PUBLIC plansim_scene_export plansim_sim
  PRIVATE plansim::opencv yaml-cpp nlohmann_json::nlohmann_json)

add_executable(plansim-world plansim_world.cpp)
target_link_libraries(plansim-world PRIVATE plansim_world_import CLI11::CLI11)
