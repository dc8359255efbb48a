# plansim_campaign: campaigns of missions (spec, expansion, one mission into a
# folder, the report and its page). Built on the mission layer alone, so that
# plansim-run and plansim-campaign need no server, and the server core builds on it.
add_library(plansim_campaign STATIC
  campaign_folder.cpp
  campaign_report.cpp
  campaign_spec.cpp
  mission_folder.cpp
  report_page.cpp
  slurm_job.cpp)
target_link_libraries(plansim_campaign PUBLIC plansim_mission nlohmann_json::nlohmann_json PRIVATE plansim_sim
  Threads::Threads)
