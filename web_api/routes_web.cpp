#include "web/web_assets.hpp"
#include "web_api/error.hpp"
#include "web_api/routes.hpp"

namespace plansim::web_api {

// Everything the page loads comes from this server and nothing runs inline,
// so text a mission or its PDDL brings can never become script or style.
static const char* kContentSecurityPolicy =
    "default-src 'self'; img-src 'self' blob:; media-src 'self' blob:; object-src 'none'; "
    "base-uri 'none'; form-action 'self'; frame-ancestors 'none'";

bool is_web_page(const std::string& path) {
    return path == "/" || path.rfind("/ui/", 0) == 0 || path.rfind("/web/", 0) == 0;
}

static void send_asset(httplib::Response& res, const std::string& name) {
    const web::WebAsset* asset = web::find_web_asset(name);
    if (!asset) throw ApiError::not_found("web asset " + name);
    res.set_header("Content-Security-Policy", kContentSecurityPolicy);
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Referrer-Policy", "no-referrer");
    res.set_header("Cache-Control", "no-cache");
    res.set_content(std::string(asset->bytes), std::string(asset->content_type));
}

void add_web_routes(Router& router) {
    // The viewer routes in the browser: every /ui/ path is the one page.
    for (const char* page : {"/", "/ui/.*"})
        router.get(page,
                   [](const httplib::Request&, httplib::Response& res) { send_asset(res, "index.html"); });
    router.get("/web/([A-Za-z0-9_-]+\\.[a-z]+)",
               [](const httplib::Request& req, httplib::Response& res) { send_asset(res, req.matches[1]); });
}

}  // namespace plansim::web_api
