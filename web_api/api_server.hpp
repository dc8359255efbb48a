// The HTTP server of plansim: cpp-httplib, tuned (TCP_NODELAY, a thread pool
// sized at run time, long keep-alive), with the API's cross-cutting rules in
// one place: the bearer token, CORS, the body limit, the JSON error format,
// 405 for a known path with another method, and no exception ever escaping a
// handler. The routes themselves live in routes_*.cpp.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <string>

#include "web_api/connection_limits.hpp"
#include "web_api/planning_endpoints.hpp"

namespace plansim::server {
class WorldCatalog;
class MissionManager;
class Campaigns;
}  // namespace plansim::server

namespace plansim::web_api {

struct ApiOptions {
    std::string host = "127.0.0.1";
    int port = 8080;          // 0: any free port (bound_port() says which)
    std::string token;        // empty: no authentication (loopback only)
    std::string cors_origin;  // empty: no CORS headers
    std::size_t max_body_bytes = 5 << 20;
    std::size_t http_threads = 64;  // requests served at once (idle connections hold none)
    std::size_t max_streams = 32;   // live event streams at once (each holds a thread)
    std::size_t max_streams_per_client = 8;
    ConnectionLimits connections;
    PlanningLimits planning;
    std::size_t max_concurrent_plans = 2;  // POST /plan searches running at once
};

// True for 127.0.0.0/8, ::1 and "localhost".
bool is_loopback(const std::string& host);

class ApiServer {
public:
    // Throws std::invalid_argument when a non-loopback host has no token.
    // campaigns: the /campaigns routes; none without.
    ApiServer(ApiOptions options, server::WorldCatalog& worlds, server::MissionManager& missions,
              server::Campaigns* campaigns = nullptr);
    ~ApiServer();

    // Binds the socket (throws std::runtime_error when it cannot); returns the port.
    int bind();
    // Serves until stop(); call after bind().
    void listen();
    void stop();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace plansim::web_api
