# plansim_mission: the closed loop (MissionSpec, events, plan graph, Dispatcher,
# action controllers, MissionRun). server/README.md documents its API.
add_library(plansim_mission STATIC
  action_interface.cpp
  command_grammar.cpp
  command_listener.cpp
  command_vocabulary.cpp
  dispatcher.cpp
  events.cpp
  goal_ledger.cpp
  goal_order.cpp
  ground_action.cpp
  knowledge_writer.cpp
  mission_recording.cpp
  mission_run.cpp
  mission_spec.cpp
  mission_text.cpp
  physical_controllers.cpp
  plan_graph.cpp
  plan_monitor.cpp
  planner_json.cpp
  pose_sensing.cpp
  simulated_world.cpp
  symbolic_controller.cpp
  unreachable_cause.cpp
  world.cpp
  world_vocabulary.cpp)
target_link_libraries(plansim_mission PUBLIC plansim_planning plansim_sim plansim_speech plansim_render nlohmann_json::nlohmann_json Threads::Threads)
