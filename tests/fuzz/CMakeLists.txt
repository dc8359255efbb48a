# Fuzz targets (issue 14): each <name>_fuzz.cpp is a libFuzzer target over one
# reader of untrusted input. With PLANSIM_FUZZ (clang) each builds as
# plansim-fuzz-<name> under ASan+UBSan, and scripts/fuzz.sh runs one. In every
# build with tests, each is also linked with replay_main.cpp as the test
# FuzzReplay.<name>, which replays corpus/<name>/ (the seeds, and every
# finding kept as a regression) once. The targets need planning/ alone: the
# few sources of the other readers are compiled in, so a planning-only build
# fuzzes them all.
set(fuzz_sources_mission_spec
  ${PROJECT_SOURCE_DIR}/server/mission/mission_spec.cpp
  ${PROJECT_SOURCE_DIR}/server/mission/goal_order.cpp
  ${PROJECT_SOURCE_DIR}/sim/faults/fault.cpp
  ${PROJECT_SOURCE_DIR}/sim/world/world_spec.cpp
  ${PROJECT_SOURCE_DIR}/sim/json/object_reader.cpp)
set(fuzz_sources_http_request
  ${PROJECT_SOURCE_DIR}/web_api/router.cpp
  ${PROJECT_SOURCE_DIR}/web_api/request_json.cpp
  ${PROJECT_SOURCE_DIR}/web_api/error.cpp
  ${PROJECT_SOURCE_DIR}/web_api/planning_endpoints.cpp
  ${PROJECT_SOURCE_DIR}/server/mission/planner_json.cpp
  ${PROJECT_SOURCE_DIR}/sim/json/object_reader.cpp)
set(fuzz_libraries_http_request plansim::httplib spdlog::spdlog)
set(fuzz_sources_mission_text
  ${PROJECT_SOURCE_DIR}/server/mission/mission_text.cpp
  ${PROJECT_SOURCE_DIR}/server/mission/goal_order.cpp
  ${PROJECT_SOURCE_DIR}/server/mission/command_vocabulary.cpp
  ${PROJECT_SOURCE_DIR}/sim/speech/spoken_number.cpp)
set(fuzz_sources_http_body
  ${PROJECT_SOURCE_DIR}/web_api/request_json.cpp
  ${PROJECT_SOURCE_DIR}/web_api/error.cpp
  ${PROJECT_SOURCE_DIR}/sim/json/object_reader.cpp)

foreach(name pddl_reader plan_reader mission_spec mission_text http_body http_request)
  set(sources ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cpp ${fuzz_sources_${name}})
  if(PLANSIM_FUZZ)
    add_executable(plansim-fuzz-${name} ${sources})
    target_link_options(plansim-fuzz-${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(plansim-fuzz-${name} PRIVATE plansim_planning nlohmann_json::nlohmann_json
      ${fuzz_libraries_${name}})
  endif()
  if(PLANSIM_TESTS)
    add_executable(fuzz_replay_${name} ${sources} replay_main.cpp)
    target_link_libraries(fuzz_replay_${name} PRIVATE plansim_planning nlohmann_json::nlohmann_json
      ${fuzz_libraries_${name}})
    add_test(NAME FuzzReplay.${name} COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  endif()
endforeach()
