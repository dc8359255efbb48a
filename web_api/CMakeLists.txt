# web_api/: the routes, JSON and errors over cpp-httplib, and the OpenAPI
# document compiled in from openapi.json.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/openapi.json)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/openapi.json OPENAPI_JSON)
configure_file(openapi_document.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp @ONLY)

add_library(plansim_web_api STATIC
  api_server.cpp
  connection_park.cpp
  error.cpp
  planning_endpoints.cpp
  request_json.cpp
  router.cpp
  routes_mission_control.cpp
  routes_campaigns.cpp
  routes_missions.cpp
  routes_service.cpp
  routes_web.cpp
  routes_worlds.cpp
  kb_resources.cpp
  schema_check.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp)
target_link_libraries(plansim_web_api PUBLIC plansim_server_core plansim_web_assets plansim_planning plansim_world_import
  nlohmann_json::nlohmann_json plansim::httplib spdlog::spdlog)
