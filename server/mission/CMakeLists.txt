# plansim_mission: the closed loop (MissionSpec, events, plan graph, Dispatcher,
# action controllers, MissionRun). server/README.md documents its API.
add_library(plansim_mission STATIC
  action_interface.cpp
  dispatcher.cpp
  events.cpp
  ground_action.cpp
  knowledge_writer.cpp
  mission_run.cpp
  mission_spec.cpp
  plan_graph.cpp
  plan_monitor.cpp
  symbolic_controller.cpp
  world.cpp)
target_link_libraries(plansim_mission PUBLIC plansim_planning nlohmann_json::nlohmann_json Threads::Threads)
