# One GoogleTest executable per *_test.cpp; ctest sees every TEST as its own case.
# Tests that read ../shared/benchmarks get its path through PLANSIM_SHARED_DIR
# and skip when it is absent (a user's clone has no such folder).
get_filename_component(PLANSIM_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

function(plansim_add_tests dir lib)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE ${lib} GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE
      PLANSIM_SHARED_DIR="${PLANSIM_SHARED_DIR}"
      PLANSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      PLANSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endforeach()
endfunction()

plansim_add_tests(planning plansim_planning)
if(NOT PLANSIM_PLANNING_ONLY)
  plansim_add_tests(sim plansim_sim)
  add_dependencies(determinism_test plansim-sim)  # they run the CLI
  add_dependencies(sim_cli_test plansim-sim)
  plansim_add_tests(speech plansim_speech)
  plansim_add_tests(render plansim_render)
  add_dependencies(plansim_render_cli_test plansim-render)
  plansim_add_tests(mission plansim_mission)
  plansim_add_tests(importer plansim_world_import)
  target_link_libraries(world_import_test PRIVATE plansim_mission)  # the exam reminder on an imported map
  plansim_add_tests(campaign plansim_campaign)
  add_dependencies(campaign_run_test plansim-run plansim-campaign)  # they run the tools
  plansim_add_tests(server plansim_server_core)
  target_link_libraries(mission_store_limits_test PRIVATE plansim::sqlite3)  # writes an older database
  plansim_add_tests(http plansim_web_api)
  add_dependencies(http_contract_test plansim-server)
  add_dependencies(http_missions_test plansim-server)
  add_dependencies(http_campaigns_test plansim-server plansim-campaign)
  add_dependencies(http_end_to_end_test plansim-server)
  add_dependencies(http_connections_test plansim-server)
  add_dependencies(http_restart_cycles_test plansim-server)
  add_dependencies(http_storage_limits_test plansim-server)
  add_dependencies(http_worlds_test plansim-server)
  add_dependencies(http_mission_text_test plansim-server)
  add_dependencies(http_web_viewer_test plansim-server)
endif()

# A campaign through a real one-node Slurm cluster on localhost (munged,
# slurmctld, slurmd from a generated slurm.conf); 77 is a skip, with the
# reason (not root, or slurm-wlm/munge missing). Label: slurm.
if(NOT PLANSIM_PLANNING_ONLY)
  add_test(NAME slurm.campaign COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_campaign_test.sh
    ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm.campaign PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS slurm)
endif()

# web_api/'s connection park alone: it needs cpp-httplib and no other module,
# so the planning-only sanitizer build (scripts/sanitize.sh) runs it too.
add_executable(connection_park_test web_api/connection_park_test.cpp
  ${PROJECT_SOURCE_DIR}/web_api/connection_park.cpp ${PROJECT_SOURCE_DIR}/web_api/error.cpp)
target_include_directories(connection_park_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(connection_park_test PRIVATE plansim::httplib nlohmann_json::nlohmann_json
  Threads::Threads GTest::gtest_main)
gtest_discover_tests(connection_park_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The web viewer in a real browser: each tests/browser/*.test.mjs starts its own
# plansim-server and drives Debian's chromium with puppeteer-core (npm ci in
# tests/browser, scripts/install-deps.sh does it); 77 is a skip, with the reason.
if(NOT PLANSIM_PLANNING_ONLY)
  find_program(PLANSIM_NODE node)
  if(PLANSIM_NODE)
    file(GLOB browser_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/browser/*.test.mjs)
    foreach(src ${browser_tests})
      get_filename_component(name ${src} NAME)
      string(REPLACE ".test.mjs" "" name ${name})
      add_test(NAME browser.${name} COMMAND ${PLANSIM_NODE} ${src})
      set_tests_properties(browser.${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120
        ENVIRONMENT "PLANSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};PLANSIM_BINARY_DIR=${PROJECT_BINARY_DIR}")
    endforeach()
    # A campaign of nine campus missions runs before its page is opened.
    set_tests_properties(browser.campaign_report PROPERTIES TIMEOUT 300)
  else()
    message(STATUS "browser tests: no node found, not registered")
  endif()
endif()
