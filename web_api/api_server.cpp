#include "web_api/api_server.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>

#include <algorithm>
#include <charconv>
#include <optional>
#include <stdexcept>
#include <utility>

#include <spdlog/spdlog.h>

#include "web_api/connection_park.hpp"
#include "web_api/error.hpp"
#include "web_api/router.hpp"
#include "web_api/routes.hpp"

namespace plansim::web_api {

bool is_loopback(const std::string& host) {
    if (host == "localhost" || host == "::1") return true;
    in_addr addr{};
    return inet_pton(AF_INET, host.c_str(), &addr) == 1 && (ntohl(addr.s_addr) >> 24) == 127;
}

namespace {

// An answer for a Content-Length header that cannot be honoured: not a
// plain decimal number of bytes (400), or more than `limit` (413).
std::optional<std::pair<int, nlohmann::json>> refuse_length(const std::string& header, std::size_t limit) {
    if (header.empty()) return std::nullopt;
    std::uint64_t n = 0;
    const auto [end, ec] = std::from_chars(header.data(), header.data() + header.size(), n);
    if (ec == std::errc::result_out_of_range ||
        (ec == std::errc() && end == header.data() + header.size() && n > limit))
        return std::pair{
            413, error_body("too_large", "the body is over the limit of " + std::to_string(limit) + " bytes",
                            {{"limit", limit}})};
    if (ec != std::errc() || end != header.data() + header.size())
        return std::pair{400, error_body("invalid_header",
                                         "Content-Length must be a number of bytes, not '" + header + "'")};
    return std::nullopt;
}

// Equal-time comparison, so the token cannot be guessed byte by byte from timings.
bool same_secret(const std::string& given, const std::string& token) {
    if (given.size() != token.size()) return false;
    unsigned char diff = 0;
    for (std::size_t i = 0; i < token.size(); ++i) diff |= static_cast<unsigned char>(given[i] ^ token[i]);
    return diff == 0;
}

}  // namespace

// cpp-httplib 0.11 listens with a backlog of 5: a burst of new connections
// overflows it and waits for the SYN to be retransmitted, a full second.
// Listening again on the bound socket widens it.
class WideBacklogServer : public ParkingServer {
public:
    using ParkingServer::ParkingServer;
    void widen_backlog() { ::listen(svr_sock_, SOMAXCONN); }
};

// The park buffers bodies up to the API's own limit.
static ConnectionLimits connection_limits(const ApiOptions& options) {
    ConnectionLimits limits = options.connections;
    limits.max_body_bytes = options.max_body_bytes;
    return limits;
}

struct ApiServer::Impl {
    ApiOptions options;
    WideBacklogServer http;
    std::atomic<bool> stopping{false};
    RouteContext ctx;
    Router router{http};

    Impl(ApiOptions opts, server::WorldCatalog& worlds, server::MissionManager& missions,
         server::Campaigns* campaigns)
        : options(std::move(opts)),
          http(connection_limits(options), options.http_threads + options.max_streams),
          ctx{options, worlds, missions, stopping} {
        ctx.campaigns = campaigns;
        tune();
        guard();
        add_service_routes(router, ctx);
        add_planning_routes(router, ctx);
        add_world_routes(router, ctx);
        add_mission_routes(router, ctx);
        add_mission_control_routes(router, ctx);
        if (campaigns) add_campaign_routes(router, ctx);
        add_web_routes(router);
    }

    void tune() {
        // Without TCP_NODELAY a small response waits for the client's delayed
        // ACK: ~40 ms stalls and a few hundred requests per second.
        http.set_tcp_nodelay(true);
        http.set_keep_alive_max_count(1000);
        http.set_read_timeout(10);
        http.set_write_timeout(10);
        http.set_payload_max_length(options.max_body_bytes);
    }

    void guard() {
        http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
            // `curl -X POST URL` sends no Content-Length, which cpp-httplib
            // answers with 400 before any route: an absent body is an empty one.
            if ((req.method == "POST" || req.method == "DELETE") && !req.has_header("Content-Length") &&
                !req.has_header("Transfer-Encoding"))
                const_cast<httplib::Request&>(req).set_header("Content-Length", "0");
            // A length that is no decimal number (-1) or is over the limit
            // (2^64) is answered before any body is read: cpp-httplib would
            // wait for the body until its read timeout first.
            if (const auto refusal =
                    refuse_length(req.get_header_value("Content-Length"), options.max_body_bytes)) {
                res.set_header("Connection", "close");
                send_json(res, refusal->first, refusal->second);
                return httplib::Server::HandlerResponse::Handled;
            }
            if (!options.cors_origin.empty()) add_cors(res);
            if (req.method == "OPTIONS" && !options.cors_origin.empty()) {
                res.status = 204;
                return httplib::Server::HandlerResponse::Handled;
            }
            if (options.token.empty() || req.path == "/health" || is_web_page(req.path))
                return httplib::Server::HandlerResponse::Unhandled;
            // The scheme is case-insensitive (RFC 9110 11.1): "bearer" is "Bearer".
            const std::string auth = req.get_header_value("Authorization");
            const std::size_t space = auth.find(' ');
            std::string scheme = auth.substr(0, space);
            std::transform(scheme.begin(), scheme.end(), scheme.begin(),
                           [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
            if (scheme == "bearer" && space != std::string::npos &&
                same_secret(auth.substr(auth.find_first_not_of(' ', space)), options.token))
                return httplib::Server::HandlerResponse::Unhandled;
            res.set_header("WWW-Authenticate", "Bearer");
            send_json(res, 401, error_body("unauthorized", "a valid bearer token is required"));
            return httplib::Server::HandlerResponse::Handled;
        });
        // Statuses cpp-httplib sets itself (404 without a route, 413, 400 on a
        // bad request line) arrive here with no body: give them ours.
        http.set_error_handler(httplib::Server::HandlerWithResponse([this](const httplib::Request& req,
                                                                           httplib::Response& res) {
            if (!res.body.empty() || res.status == 204) return httplib::Server::HandlerResponse::Unhandled;
            if (res.status == 404) {
                std::string allowed = router.allowed_methods(req.path);
                if (!allowed.empty()) {
                    res.set_header("Allow", allowed);
                    send_json(res, 405,
                              error_body("method_not_allowed", req.method + " is not allowed on " + req.path +
                                                                   " (allowed: " + allowed + ")"));
                } else {
                    send_json(res, 404, error_body("not_found", "no resource at " + req.path));
                }
            } else if (res.status == 413) {
                send_json(res, 413,
                          error_body("too_large",
                                     "the body is over the limit of " +
                                         std::to_string(options.max_body_bytes) + " bytes",
                                     {{"limit", options.max_body_bytes}}));
            } else {
                send_json(
                    res, res.status,
                    error_body("http_" + std::to_string(res.status), "the request could not be served"));
            }
            return httplib::Server::HandlerResponse::Handled;
        }));
        http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr e) {
            send_exception(res, e);
        });
        http.set_logger([](const httplib::Request& req, const httplib::Response& res) {
            if (res.status >= 500 && res.status != 503)  // 503 is back-pressure, not a fault
                spdlog::warn("{} {} -> {}", req.method, req.path, res.status);
            else
                spdlog::debug("{} {} -> {}", req.method, req.path, res.status);
        });
    }

    void add_cors(httplib::Response& res) const {
        res.set_header("Access-Control-Allow-Origin", options.cors_origin);
        res.set_header("Access-Control-Allow-Methods", "GET, POST, DELETE, OPTIONS");
        res.set_header("Access-Control-Allow-Headers", "Authorization, Content-Type, Range");
        res.set_header("Access-Control-Expose-Headers", "Content-Range, Retry-After, Location");
    }
};

ApiServer::ApiServer(ApiOptions options, server::WorldCatalog& worlds, server::MissionManager& missions,
                     server::Campaigns* campaigns) {
    if (!is_loopback(options.host) && options.token.empty())
        throw std::invalid_argument("binding " + options.host +
                                    " (not loopback) needs a token (--token or PLANSIM_TOKEN)");
    impl_ = std::make_unique<Impl>(std::move(options), worlds, missions, campaigns);
}

ApiServer::~ApiServer() = default;

int ApiServer::bind() {
    const auto& o = impl_->options;
    int port = o.port;
    if (port == 0)
        port = impl_->http.bind_to_any_port(o.host);
    else if (!impl_->http.bind_to_port(o.host, port))
        port = -1;
    if (port < 0) throw std::runtime_error("cannot bind " + o.host + ":" + std::to_string(o.port));
    impl_->http.widen_backlog();
    return port;
}

void ApiServer::listen() {
    impl_->http.listen_after_bind();
    impl_->http.close_connections();
}

void ApiServer::stop() {
    impl_->stopping = true;
    impl_->http.stop();
}

}  // namespace plansim::web_api
