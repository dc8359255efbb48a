# The planner bench (issue 3, items 8 and 9): `cmake --build BUILD --target bench`
# builds plansim-bench-planner and runs it with its defaults (60 s per problem,
# the first 5 problems of each domain of ../shared/benchmarks, the scaled exam
# reminder), writing docs/benchmarks.md up to the sections of the other
# benches, which it keeps. PLANSIM_BENCH_ARGS adds arguments,
# e.g. -DPLANSIM_BENCH_ARGS="--time-limit;5;--first;2".
get_filename_component(PLANSIM_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
set(PLANSIM_BENCH_ARGS "" CACHE STRING "Arguments for plansim-bench-planner when the bench target runs it")

add_executable(plansim-bench-planner planner_bench.cpp child_run.cpp)
target_link_libraries(plansim-bench-planner PRIVATE plansim_planning CLI11::CLI11)
target_compile_definitions(plansim-bench-planner PRIVATE
  PLANSIM_SHARED_DIR="${PLANSIM_SHARED_DIR}"
  PLANSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_custom_target(bench
  COMMAND plansim-bench-planner ${PLANSIM_BENCH_ARGS}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  USES_TERMINAL
  COMMENT "Running the planner bench (writes docs/benchmarks.md)")

if(PLANSIM_TESTS)
  add_executable(child_run_test child_run_test.cpp child_run.cpp)
  target_link_libraries(child_run_test PRIVATE GTest::gtest_main)
  gtest_discover_tests(child_run_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
  add_test(NAME PlannerBench.KeepsTheSectionsWrittenByHand
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:plansim-bench-planner>
      -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/keeps_hand_sections.md
      -P ${CMAKE_CURRENT_SOURCE_DIR}/keeps_hand_sections.cmake)
  set_tests_properties(PlannerBench.KeepsTheSectionsWrittenByHand PROPERTIES TIMEOUT 60)
endif()

# The module benches: plansim-bench-<module> and a target bench-<module> that
# runs it from the source folder; `bench` runs them all.
function(plansim_add_bench module comment)
  add_executable(plansim-bench-${module} ${module}_bench.cpp)
  target_link_libraries(plansim-bench-${module} PRIVATE ${ARGN} CLI11::CLI11)
  target_compile_definitions(plansim-bench-${module} PRIVATE
    PLANSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PLANSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_custom_target(bench-${module} COMMAND plansim-bench-${module} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    USES_TERMINAL COMMENT "Running the ${module} bench (${comment})")
  add_dependencies(bench bench-${module})
endfunction()

# Issue 15: coverage on the classical and numeric problems of ../shared/pddl-corpus.
plansim_add_bench(corpus "the planner on the classical and numeric corpus problems" plansim_planning)
target_compile_definitions(plansim-bench-corpus PRIVATE PLANSIM_SHARED_DIR="${PLANSIM_SHARED_DIR}")
target_sources(plansim-bench-corpus PRIVATE child_run.cpp)

if(NOT PLANSIM_PLANNING_ONLY)
  plansim_add_bench(sim "navigation's real-time factor, OMPL plan times" plansim_sim)
  plansim_add_bench(speech "synthesis, recognition, an SNR sweep" plansim_speech)
  plansim_add_bench(render "frames/s of rendering, encoding and the pipeline" plansim_render)
  plansim_add_bench(mission "the five-room campus mission, without rendering" plansim_mission)
  plansim_add_bench(resilience "issue 13's fault matrix: recovery rates and costs" plansim_mission)
  plansim_add_bench(text "missions read from sentences, typed and spoken" plansim_mission)
  plansim_add_bench(campaign "campaign throughput vs cores x one mission, the report over 1,000 missions"
    plansim_campaign)
  plansim_add_bench(import "a 4000 x 4000 ROS map imported; OMPL on an imported map" plansim_world_import)
  plansim_add_bench(http "GET /health with wrk, 200 concurrent mission submissions"
    plansim::httplib nlohmann_json::nlohmann_json Threads::Threads)
  add_dependencies(plansim-bench-http plansim-server)
endif()

# The web viewer's numbers (issue 18) come from two browser tests, which print
# them against their targets: this target runs them for their figures alone.
find_program(PLANSIM_NODE node)
if(NOT PLANSIM_PLANNING_ONLY AND PLANSIM_NODE)
  set(web_env PLANSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR} PLANSIM_BINARY_DIR=${PROJECT_BINARY_DIR})
  add_custom_target(bench-web
    COMMAND ${CMAKE_COMMAND} -E env ${web_env} ${PLANSIM_NODE} tests/browser/mission_live.test.mjs
    COMMAND ${CMAKE_COMMAND} -E env ${web_env} ${PLANSIM_NODE} tests/browser/list.test.mjs
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} USES_TERMINAL
    COMMENT "Running the web viewer's browser measurements (first paint, live events, 1,000-mission list)")
  add_dependencies(bench-web plansim-server)
  add_dependencies(bench bench-web)
endif()
