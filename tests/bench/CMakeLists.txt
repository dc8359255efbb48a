# The planner bench (issue 3, items 8 and 9): `cmake --build BUILD --target bench`
# builds plansim-bench-planner and runs it with its defaults (60 s per problem,
# the first 5 problems of each domain of ../shared/benchmarks, the scaled exam
# reminder), writing docs/benchmarks.md. PLANSIM_BENCH_ARGS adds arguments,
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
endif()

# The HTTP bench (issue 6): `cmake --build BUILD --target bench-http` runs
# plansim-bench-http (wrk on /health, 200 concurrent mission submissions).
if(NOT PLANSIM_PLANNING_ONLY)
  add_executable(plansim-bench-http http_bench.cpp)
  target_link_libraries(plansim-bench-http PRIVATE plansim::httplib nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads)
  target_compile_definitions(plansim-bench-http PRIVATE
    PLANSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PLANSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(plansim-bench-http plansim-server)
  add_custom_target(bench-http COMMAND plansim-bench-http USES_TERMINAL
    COMMENT "Running the HTTP bench (GET /health with wrk, 200 concurrent mission submissions)")
  add_dependencies(bench bench-http)
endif()

# The speech bench: `cmake --build BUILD --target bench-speech` runs it.
if(NOT PLANSIM_PLANNING_ONLY)
  add_executable(plansim-bench-speech speech_bench.cpp)
  target_link_libraries(plansim-bench-speech PRIVATE plansim_speech)
  add_custom_target(bench-speech COMMAND plansim-bench-speech USES_TERMINAL
    COMMENT "Running the speech bench")
  add_dependencies(bench bench-speech)
endif()

# plansim-bench-mission (issue 7): the campus mission's simulated time over wall time.
if(NOT PLANSIM_PLANNING_ONLY)
  add_executable(plansim-bench-mission mission_bench.cpp)
  target_link_libraries(plansim-bench-mission PRIVATE plansim_mission CLI11::CLI11)
  target_compile_definitions(plansim-bench-mission PRIVATE PLANSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_custom_target(bench-mission COMMAND plansim-bench-mission USES_TERMINAL
    COMMENT "Running the mission bench (the five-room campus mission, without rendering)")
  add_dependencies(bench bench-mission)
endif()

# The render bench (issue 5): `cmake --build BUILD --target bench-render`.
if(NOT PLANSIM_PLANNING_ONLY)
  add_executable(plansim-bench-render render_bench.cpp)
  target_link_libraries(plansim-bench-render PRIVATE plansim_render CLI11::CLI11)
  target_compile_definitions(plansim-bench-render PRIVATE PLANSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_custom_target(bench-render COMMAND plansim-bench-render USES_TERMINAL COMMENT "Running the render bench")
  add_dependencies(bench bench-render)
endif()

# The simulation bench (issue 4): `cmake --build BUILD --target bench-sim`.
if(NOT PLANSIM_PLANNING_ONLY)
  add_executable(plansim-bench-sim sim_bench.cpp)
  target_link_libraries(plansim-bench-sim PRIVATE plansim_sim CLI11::CLI11)
  target_compile_definitions(plansim-bench-sim PRIVATE PLANSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_custom_target(bench-sim COMMAND plansim-bench-sim WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} USES_TERMINAL
    COMMENT "Running the simulation bench")
  add_dependencies(bench bench-sim)
endif()
