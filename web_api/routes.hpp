// The route groups of the API, each added to the Router by one function.
#pragma once

#include <atomic>

#include "server/world_maps.hpp"
#include "web_api/api_server.hpp"
#include "web_api/router.hpp"

namespace plansim::web_api {

// What every route group may read: the options and the shutdown flag.
struct RouteContext {
    RouteContext(const ApiOptions& o, const server::WorldCatalog& w, server::MissionManager& m,
                 std::atomic<bool>& s)
        : options(o), worlds(w), missions(m), stopping(s) {}

    const ApiOptions& options;
    const server::WorldCatalog& worlds;
    server::MissionManager& missions;
    std::atomic<bool>& stopping;
    server::WorldMaps maps;
    std::atomic<int> plans_running{0};
    std::atomic<int> streams_open{0};
};

// GET /health, GET /openapi.json
void add_service_routes(Router& router, RouteContext& ctx);
// POST /plan, POST /validate, GET /worlds, /worlds/{world}, /worlds/{world}/map.png
void add_planning_routes(Router& router, RouteContext& ctx);
// /missions and everything under it
void add_mission_routes(Router& router, RouteContext& ctx);

// The request body as JSON (415/400 on faults).
nlohmann::json json_body(const httplib::Request& req);

}  // namespace plansim::web_api
