// /campaigns: Monte-Carlo campaigns of missions (server/campaigns.hpp), their
// progress, cancel, and the report as JSON, a page and its plots.
#include "server/campaign/report_page.hpp"
#include "server/campaigns.hpp"
#include "sim/json/object_reader.hpp"
#include "web_api/error.hpp"
#include "web_api/request_json.hpp"
#include "web_api/routes.hpp"

namespace plansim::web_api {
namespace {

using nlohmann::json;

const char* kId = "(c[0-9]+)";

json report_of(server::Campaigns& campaigns, const std::string& id) {
    auto report = campaigns.report(id);
    if (!report) throw ApiError::not_found("campaign " + id);
    return *report;
}

}  // namespace

void add_campaign_routes(Router& router, RouteContext& ctx) {
    server::Campaigns& campaigns = *ctx.campaigns;
    router.post("/campaigns", [&campaigns](const httplib::Request& req, httplib::Response& res) {
        server::CampaignRecord record;
        try {
            record = campaigns.submit(json_body(req));
        } catch (const mission::SpecError& e) {
            throw spec_error(e);
        } catch (const mission::WorldError& e) {
            throw ApiError(422, "world_unusable", e.what(), {{"field", "world"}});
        }
        res.set_header("Location", "/campaigns/" + record.id);
        send_json(res, 201, *campaigns.describe(record.id));
    });
    router.post("/campaigns/import", [&campaigns](const httplib::Request& req, httplib::Response& res) {
        const json body = json_body(req);
        sim::ObjectReader r(body, "");
        const std::string dir = r.required_string("dir");
        r.finish();
        server::CampaignRecord record;
        try {
            record = campaigns.import_folder(dir);
        } catch (const mission::SpecError& e) {
            throw spec_error(e);
        }
        res.set_header("Location", "/campaigns/" + record.id);
        send_json(res, 201, *campaigns.describe(record.id));
    });
    router.get("/campaigns", [&campaigns](const httplib::Request&, httplib::Response& res) {
        send_json(res, 200, {{"campaigns", campaigns.list()}});
    });
    router.get(std::string("/campaigns/") + kId,
               [&campaigns](const httplib::Request& req, httplib::Response& res) {
                   const std::string id = req.matches[1];
                   auto c = campaigns.describe(id);
                   if (!c) throw ApiError::not_found("campaign " + id);
                   send_json(res, 200, *c);
               });
    router.post(std::string("/campaigns/") + kId + "/cancel",
                [&campaigns](const httplib::Request& req, httplib::Response& res) {
                    const std::string id = req.matches[1];
                    switch (campaigns.cancel(id)) {
                        case server::Campaigns::CancelResult::not_found:
                            throw ApiError::not_found("campaign " + id);
                        case server::Campaigns::CancelResult::already_finished:
                            throw ApiError::conflict("campaign " + id + " is no longer running");
                        case server::Campaigns::CancelResult::cancelled: break;
                    }
                    send_json(res, 200, *campaigns.describe(id));
                });
    router.get(std::string("/campaigns/") + kId + "/report",
               [&campaigns](const httplib::Request& req, httplib::Response& res) {
                   send_json(res, 200, report_of(campaigns, req.matches[1]));
               });
    router.get(std::string("/campaigns/") + kId + "/report.html",
               [&campaigns](const httplib::Request& req, httplib::Response& res) {
                   // The page's one inline style sheet and its inline SVG; nothing else, nothing fetched.
                   res.set_header("Content-Security-Policy", "default-src 'none'; style-src 'unsafe-inline'");
                   res.set_content(campaign::report_html(report_of(campaigns, req.matches[1])), "text/html");
               });
    router.get(std::string("/campaigns/") + kId + "/plots/([a-z_]+)\\.svg",
               [&campaigns](const httplib::Request& req, httplib::Response& res) {
                   const std::string name = req.matches[2];
                   const json report = report_of(campaigns, req.matches[1]);
                   try {
                       res.set_content(campaign::plot_svg(report, name), "image/svg+xml");
                   } catch (const std::out_of_range&) {
                       throw ApiError::not_found("plot " + name);
                   }
               });
}

}  // namespace plansim::web_api
