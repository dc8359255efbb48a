#include <chrono>

#include "server/mission_manager.hpp"
#include "server/world_catalog.hpp"
#include "web_api/error.hpp"
#include "web_api/openapi.hpp"
#include "web_api/planning_endpoints.hpp"
#include "web_api/request_json.hpp"
#include "web_api/routes.hpp"

namespace plansim::web_api {

nlohmann::json json_body(const httplib::Request& req) {
    return parse_json_body(req.get_header_value("Content-Type"), req.body);
}

void add_service_routes(Router& router, RouteContext& ctx) {
    auto started = std::chrono::steady_clock::now();
    router.get("/health", [&ctx, started](const httplib::Request&, httplib::Response& res) {
        double uptime = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        auto load = ctx.missions.load();
        const auto disk = ctx.missions.disk();
        send_json(res, 200,
                  {{"status", ctx.stopping ? "stopping" : "ok"},
                   {"version", "0.1.0"},
                   {"uptime_s", uptime},
                   {"queued", load.queued},
                   {"running", load.running},
                   {"workers", load.workers},
                   {"disk",
                    {{"total_bytes", disk.total_bytes},
                     {"used_bytes", disk.total_bytes - disk.free_bytes},
                     {"free_bytes", disk.free_bytes}}}});
    });
    router.get("/openapi.json", [](const httplib::Request&, httplib::Response& res) {
        res.set_content(std::string(openapi_document()), "application/json");
    });
}

namespace {

// A slot of the POST /plan searches: each one holds a CPU for its time limit,
// so beyond the limit a request is told to come back.
class PlanSlot {
public:
    PlanSlot(std::atomic<int>& running, int limit) : running_(running) {
        if (running_.fetch_add(1) >= limit) {
            running_.fetch_sub(1);
            throw ApiError::busy(503, "the planner is busy with other /plan requests", 2);
        }
    }
    ~PlanSlot() { running_.fetch_sub(1); }
    PlanSlot(const PlanSlot&) = delete;
    PlanSlot& operator=(const PlanSlot&) = delete;

private:
    std::atomic<int>& running_;
};

}  // namespace

void add_planning_routes(Router& router, RouteContext& ctx) {
    router.post("/plan", [&ctx](const httplib::Request& req, httplib::Response& res) {
        nlohmann::json body = json_body(req);
        PlanSlot slot(ctx.plans_running, static_cast<int>(ctx.options.max_concurrent_plans));
        send_json(res, 200, plan_endpoint(body, ctx.options.planning, &ctx.stopping));
    });
    router.post("/validate", [&ctx](const httplib::Request& req, httplib::Response& res) {
        send_json(res, 200, validate_endpoint(json_body(req), ctx.options.planning));
    });
}

}  // namespace plansim::web_api
