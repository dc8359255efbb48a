#include "web_api/router.hpp"

#include <spdlog/spdlog.h>

#include "sim/json/object_reader.hpp"
#include "web_api/error.hpp"

namespace plansim::web_api {

void send_json(httplib::Response& res, int status, const nlohmann::json& body) {
    res.status = status;
    // Replace invalid UTF-8 instead of throwing: a PDDL message may quote
    // whatever bytes a client sent.
    res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "application/json");
}

void send_exception(httplib::Response& res, std::exception_ptr error) {
    try {
        std::rethrow_exception(error);
    } catch (const ApiError& e) {
        if (e.details().contains("retry_after_s"))
            res.set_header("Retry-After", std::to_string(e.details()["retry_after_s"].get<int>()));
        if (e.details().contains("content_range"))  // a 416
            res.set_header("Content-Range", e.details()["content_range"].get<std::string>());
        send_json(res, e.status(), e.body());
    } catch (const sim::FieldError& e) {  // a request field that does not fit, read by sim's ObjectReader
        send_exception(res, std::make_exception_ptr(ApiError::invalid_field(e.field(), e.message())));
    } catch (const std::exception& e) {
        spdlog::error("internal error: {}", e.what());
        send_json(res, 500, error_body("internal", e.what()));
    } catch (...) {
        spdlog::error("internal error: unknown exception");
        send_json(res, 500, error_body("internal", "unknown error"));
    }
}

void Router::add(const std::string& method, const std::string& pattern, Handler h) {
    routes_.push_back({method, std::regex(pattern)});
    auto wrapped = [h = std::move(h)](const httplib::Request& req, httplib::Response& res) {
        try {
            h(req, res);
        } catch (...) {
            res.headers.clear();
            send_exception(res, std::current_exception());
        }
    };
    if (method == "GET")
        http_.Get(pattern, wrapped);
    else if (method == "POST")
        http_.Post(pattern, wrapped);
    else if (method == "DELETE")
        http_.Delete(pattern, wrapped);
}

std::string Router::allowed_methods(const std::string& path) const {
    std::string out;
    for (const auto& r : routes_) {
        if (!std::regex_match(path, r.pattern) || out.find(r.method) != std::string::npos) continue;
        if (!out.empty()) out += ", ";
        out += r.method;
    }
    return out;
}

}  // namespace plansim::web_api
