# server/: the closed loop (mission/) first; the HTTP server and the store build on it.
add_subdirectory(mission)
add_subdirectory(campaign)

# plansim_server_core holds what the routes call (world catalog, mission
# store, MissionManager). The executable lives in app/: it is the one part
# that includes web_api/, so the layers read app -> web_api -> core -> mission.
add_library(plansim_server_core STATIC
  campaigns.cpp
  mission_manager.cpp
  mission_reader.cpp
  world_catalog.cpp
  world_maps.cpp
  storage_keeper.cpp
  store/event_batcher.cpp
  store/mission_store.cpp)
target_link_libraries(plansim_server_core PUBLIC plansim_campaign plansim_mission plansim_planning
  nlohmann_json::nlohmann_json PRIVATE plansim_sim plansim::sqlite3 spdlog::spdlog)

add_library(plansim_worlds_dir STATIC app/worlds_dir.cpp)
target_compile_definitions(plansim_worlds_dir PRIVATE PLANSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(plansim-server app/main.cpp app/config.cpp)
target_link_libraries(plansim-server PRIVATE plansim_web_api plansim_server_core plansim_worlds_dir
  CLI11::CLI11 spdlog::spdlog)

# The campaign tools: one mission, and a campaign, without a server.
add_executable(plansim-run app/plansim_run.cpp)
target_link_libraries(plansim-run PRIVATE plansim_campaign plansim_worlds_dir CLI11::CLI11 Threads::Threads)
add_executable(plansim-campaign app/plansim_campaign.cpp)
target_link_libraries(plansim-campaign PRIVATE plansim_campaign plansim_worlds_dir CLI11::CLI11)
