// The error format of the API: every failure a client sees is
//   {"error": {"code": "invalid_field", "message": "...", ...details}}
// with the HTTP status that says who is at fault. Handlers throw ApiError; the
// server turns it (and anything else thrown) into that body.
#pragma once

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace plansim::web_api {

class ApiError : public std::runtime_error {
public:
    ApiError(int status, std::string code, const std::string& message,
             nlohmann::json details = nlohmann::json::object())
        : std::runtime_error(message),
          status_(status),
          code_(std::move(code)),
          details_(std::move(details)) {}

    int status() const { return status_; }
    const std::string& code() const { return code_; }
    const nlohmann::json& details() const { return details_; }
    nlohmann::json body() const;

    // The common ones, so the status and code of a kind of fault are chosen once.
    static ApiError invalid_field(const std::string& field, const std::string& message);
    static ApiError not_found(const std::string& what);
    static ApiError conflict(const std::string& message);
    // 429 (this client should slow down) or 503 (the server is saturated);
    // both carry Retry-After.
    static ApiError busy(int status, const std::string& message, int retry_after_s);

private:
    int status_;
    std::string code_;
    nlohmann::json details_;
};

nlohmann::json error_body(const std::string& code, const std::string& message,
                          const nlohmann::json& details = nlohmann::json::object());

}  // namespace plansim::web_api
