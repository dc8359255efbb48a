#include "web_api/error.hpp"
#include "web_api/routes.hpp"

namespace plansim::web_api {

void add_mission_routes(Router& router, RouteContext& ctx) {
    if (ctx.missions != nullptr) return;
    auto unavailable = [](const httplib::Request&, httplib::Response&) {
        throw ApiError(503, "unavailable", "this server was built without the mission loop");
    };
    router.get("/missions(/.*)?", unavailable);
    router.post("/missions(/.*)?", unavailable);
}

}  // namespace plansim::web_api
