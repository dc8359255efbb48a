// The route groups of the API, each added to the Router by one function.
#pragma once

#include <atomic>
#include <map>
#include <mutex>
#include <string>

#include "server/campaigns.hpp"
#include "server/world_maps.hpp"
#include "web_api/api_server.hpp"
#include "web_api/error.hpp"
#include "web_api/router.hpp"

namespace plansim::web_api {

// The live event streams, in all and per client address: each holds a
// thread for as long as it is open.
class StreamSeats {
public:
    StreamSeats(std::size_t max_total, std::size_t max_per_client)
        : max_total_(max_total), max_per_client_(max_per_client) {}
    // Takes a seat for `client`; throws ApiError 503 (all taken) or 429 (the client's taken).
    void take(const std::string& client);
    void release(const std::string& client);

private:
    std::size_t max_total_, max_per_client_;
    std::mutex mutex_;
    std::size_t open_ = 0;
    std::map<std::string, std::size_t> per_client_;
};

// What every route group may read: the options and the shutdown flag.
struct RouteContext {
    RouteContext(const ApiOptions& o, server::WorldCatalog& w, server::MissionManager& m,
                 std::atomic<bool>& s)
        : options(o), worlds(w), missions(m), stopping(s) {}

    const ApiOptions& options;
    server::WorldCatalog& worlds;
    server::MissionManager& missions;
    server::Campaigns* campaigns = nullptr;  // the /campaigns routes are added only with them
    std::atomic<bool>& stopping;
    server::WorldMaps maps;
    std::atomic<int> plans_running{0};
    StreamSeats streams{options.max_streams, options.max_streams_per_client};
};

// GET /health, GET /openapi.json
void add_service_routes(Router& router, RouteContext& ctx);
// POST /plan, POST /validate
void add_planning_routes(Router& router, RouteContext& ctx);
// GET /worlds, /worlds/{world}, /worlds/{world}/map.png; POST /worlds (a ROS
// map uploaded and imported), DELETE /worlds/{world}
void add_world_routes(Router& router, RouteContext& ctx);
// /missions and everything under it
void add_mission_routes(Router& router, RouteContext& ctx);
// POST /missions/{id}/pause, /missions/{id}/resume
void add_mission_control_routes(Router& router, RouteContext& ctx);
// /campaigns and everything under it
void add_campaign_routes(Router& router, RouteContext& ctx);
// The viewer: GET /, /ui/... (the page), /web/{file} (its scripts and styles)
void add_web_routes(Router& router);
// The viewer's pages and assets: static, holding no mission data, so they
// are served without the token (the page asks for it and sends it itself).
bool is_web_page(const std::string& path);

// A SpecError with a place is PDDL that does not parse or fit: 422 with the
// place; any other is a field of the wrong shape: 400 naming it.
ApiError spec_error(const mission::SpecError& e);

// The request body as JSON (415/400 on faults).
nlohmann::json json_body(const httplib::Request& req);

}  // namespace plansim::web_api
