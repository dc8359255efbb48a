// The routes table over cpp-httplib: each handler is wrapped so that what it
// throws becomes the JSON error format, and the table remembers every path
// pattern so a request with the wrong method gets 405 (with Allow), not 404.
// Include only from web_api/*.cpp: httplib.h needs plansim::httplib's flags.
#pragma once

#include <functional>
#include <regex>
#include <string>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

namespace plansim::web_api {

using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;

void send_json(httplib::Response& res, int status, const nlohmann::json& body);
// The body of an exception as the error format, with the status it carries.
void send_exception(httplib::Response& res, std::exception_ptr error);

class Router {
public:
    explicit Router(httplib::Server& http) : http_(http) {}

    void get(const std::string& pattern, Handler h) { add("GET", pattern, std::move(h)); }
    void post(const std::string& pattern, Handler h) { add("POST", pattern, std::move(h)); }
    void del(const std::string& pattern, Handler h) { add("DELETE", pattern, std::move(h)); }

    // The methods of the routes whose pattern matches `path`, "GET, POST".
    std::string allowed_methods(const std::string& path) const;

private:
    void add(const std::string& method, const std::string& pattern, Handler h);

    struct Route {
        std::string method;
        std::regex pattern;
    };
    httplib::Server& http_;
    std::vector<Route> routes_;
};

}  // namespace plansim::web_api
