#include "server/mission_manager.hpp"
#include "web_api/error.hpp"
#include "web_api/routes.hpp"

namespace plansim::web_api {

void add_mission_control_routes(Router& router, RouteContext& ctx) {
    // A pause holds the mission's clock: the step in progress ends, then no
    // simulated time passes until it is resumed (mission_paused/resumed events).
    for (const bool pause : {true, false}) {
        router.post(std::string("/missions/(m[0-9]+)/") + (pause ? "pause" : "resume"),
                    [&ctx, pause](const httplib::Request& req, httplib::Response& res) {
                        const std::string id = req.matches[1];
                        auto run = ctx.missions.live(id);
                        if (!run) {
                            const auto record = ctx.missions.store().get(id);
                            if (!record) throw ApiError::not_found("mission " + id);
                            throw ApiError::conflict("mission " + id + " is " + record->status +
                                                     ": only a running mission can be paused or resumed");
                        }
                        pause ? run->pause() : run->resume();
                        send_json(res, 202, {{"id", id}, {"paused", pause}});
                    });
    }
}

}  // namespace plansim::web_api
