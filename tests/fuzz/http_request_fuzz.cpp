// Fuzz target: a whole HTTP request as bytes, along the path a client's
// request takes in plansim-server: cpp-httplib's request parser, the Router
// (its patterns, and the wrapping that turns what a handler throws into the
// error format), the JSON body, a path segment and query
// parameters, and the two routes that need no mission, POST /plan and
// POST /validate, on the real planner and validator. Any answer of 500 or
// more is a finding: bad input must be a 4xx.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <httplib.h>

#include "web_api/error.hpp"
#include "web_api/planning_endpoints.hpp"
#include "web_api/request_json.hpp"
#include "web_api/router.hpp"

namespace {

using namespace plansim::web_api;

// The request's bytes in, the response's bytes out.
class MemoryStream : public httplib::Stream {
public:
    explicit MemoryStream(std::string request) : in_(std::move(request)) {}
    bool is_readable() const override { return at_ < in_.size(); }
    bool is_writable() const override { return true; }
    ssize_t read(char* ptr, size_t size) override {
        const std::size_t n = std::min(size, in_.size() - at_);
        in_.copy(ptr, n, at_);
        at_ += n;
        return static_cast<ssize_t>(n);
    }
    ssize_t write(const char* ptr, size_t size) override {
        out.append(ptr, size);
        return static_cast<ssize_t>(size);
    }
    void get_remote_ip_and_port(std::string& ip, int& port) const override {
        ip = "127.0.0.1";
        port = 40000;
    }
    void get_local_ip_and_port(std::string& ip, int& port) const override {
        ip = "127.0.0.1";
        port = 8080;
    }
    socket_t socket() const override { return INVALID_SOCKET; }
    std::string out;

private:
    std::string in_;
    std::size_t at_ = 0;
};

class RequestPath : public httplib::Server {
public:
    RequestPath() {
        limits_.max_time_limit_s = 0.05;  // a search is bounded; its answer is what is fuzzed
        router_.post("/plan", [this](const httplib::Request& req, httplib::Response& res) {
            send_json(res, 200, plan_endpoint(body(req), limits_, nullptr));
        });
        router_.post("/validate", [this](const httplib::Request& req, httplib::Response& res) {
            send_json(res, 200, validate_endpoint(body(req), limits_));
        });
        router_.get(R"(/items/([^/]+))", [](const httplib::Request& req, httplib::Response& res) {
            const std::size_t n = path_index(req.matches[1], "item");
            const std::int64_t limit =
                query_integer("limit", req.get_param_value("limit"), req.has_param("limit"), 50, 1, 1000);
            send_json(res, 200, {{"item", n}, {"limit", limit}});
        });
        set_payload_max_length(1 << 20);
    }

    // The status of the answer to `request`; 0 when there is none (the
    // parser gave up on it, as on a closed connection).
    int answer(const std::string& request) {
        MemoryStream stream(request);
        bool closed = false;
        process_request(stream, true, closed, nullptr);
        // An Expect: 100-continue request is answered twice; the second is the answer.
        const std::string interim = "HTTP/1.1 100 Continue\r\n\r\n";
        const std::size_t at = stream.out.rfind(interim, 0) == 0 ? interim.size() : 0;
        if (stream.out.compare(at, 9, "HTTP/1.1 ") != 0) return 0;
        return std::atoi(stream.out.c_str() + at + 9);
    }

private:
    static nlohmann::json body(const httplib::Request& req) {
        return parse_json_body(req.get_header_value("Content-Type"), req.body);
    }
    PlanningLimits limits_;
    Router router_{*this};
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static RequestPath server;
    if (server.answer(std::string(reinterpret_cast<const char*>(data), size)) >= 500) std::abort();
    return 0;
}
