// Issue 14, row 5 and the connection limits: slow and idle clients do not
// hold the threads that serve everyone else; caps per client and in all are
// answered with 503, deadlines with 408. Raw sockets, since curl cannot be
// made to send a request slowly.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "tests/http/raw_client.hpp"
#include "tests/http/server_process.hpp"

namespace plansim::http_test {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

json body_of(const std::string& response) {
    const std::size_t at = response.find("\r\n\r\n");
    return at == std::string::npos ? json() : json::parse(response.substr(at + 4), nullptr, false);
}

// The case of the issue: 110 connections each sending a header line every
// second. With 4 request threads they would hold the server for as long as
// they keep sending; parked, they hold none, and the header deadline ends them.
TEST(HttpConnections, SlowHeaderSendersDoNotStarveOthersAndGet408) {
    ServerProcess s("conn_slow_headers",
                    {"--http-threads", "4", "--max-streams", "1", "--header-timeout", "3"});
    std::vector<std::unique_ptr<RawClient>> slow;
    for (int i = 0; i < 110; ++i) {
        slow.push_back(std::make_unique<RawClient>(s.port()));
        ASSERT_TRUE(slow.back()->connected());
        slow.back()->send("GET /health HTTP/1.1\r\nHost: x\r\n");
    }
    for (int second = 0; second < 4; ++second) {
        std::this_thread::sleep_for(1s);
        for (auto& c : slow) c->send("X-Slow: " + std::to_string(second) + "\r\n");
        const Response health = s.curl("/health", {"--max-time", "2"});
        EXPECT_EQ(health.status, 200) << "second " << second;
    }
    int timed_out = 0;
    for (auto& c : slow) {
        const std::string answer = c->read(2s);
        if (answer.rfind("HTTP/1.1 408", 0) == 0 && body_of(answer)["error"]["code"] == "request_timeout")
            ++timed_out;
    }
    EXPECT_EQ(timed_out, 110);
    EXPECT_EQ(s.get("/health").status, 200);
}

TEST(HttpConnections, ASlowBodyGets408AndASplitOneIsServed) {
    ServerProcess s("conn_slow_body", {"--body-timeout", "1"});
    RawClient slow(s.port());
    slow.send(
        "POST /plan HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 100\r\n\r\n{");
    const std::string answer = slow.read(3s);
    EXPECT_EQ(answer.rfind("HTTP/1.1 408", 0), 0u) << answer;
    EXPECT_NE(body_of(answer)["error"]["message"].get<std::string>().find("body"), std::string::npos);

    // A body in three pieces, each within the deadline, is one request.
    const std::string body = R"({"world": "exam_symbolic"})";
    RawClient split(s.port());
    split.send("POST /missions HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: " +
               std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n");
    std::this_thread::sleep_for(200ms);
    split.send(body.substr(0, 5));
    std::this_thread::sleep_for(200ms);
    split.send(body.substr(5));
    const std::string created = split.read(10s);
    EXPECT_EQ(created.rfind("HTTP/1.1 202", 0), 0u) << created;
}

TEST(HttpConnections, PipelinedRequestsAreAnsweredInOrderAndIdleOnesClosed) {
    ServerProcess s("conn_pipelining", {"--idle-timeout", "1"});
    RawClient c(s.port());
    c.send(
        "GET /health HTTP/1.1\r\nHost: x\r\n\r\n"
        "GET /nowhere HTTP/1.1\r\nHost: x\r\n\r\n"
        "GET /health HTTP/1.1\r\nHost: x\r\n\r\n");
    const std::string three = c.read(500ms);
    EXPECT_EQ(count(three, "HTTP/1.1 200"), 2) << three;
    EXPECT_EQ(count(three, "HTTP/1.1 404"), 1) << three;
    EXPECT_LT(three.find("HTTP/1.1 200"), three.find("HTTP/1.1 404"));
    EXPECT_FALSE(c.closed());
    // Then nothing more is sent: after the idle timeout the server closes it.
    c.read(2500ms);
    EXPECT_TRUE(c.closed());
}

TEST(HttpConnections, AHeadOver64KiBIs431) {
    ServerProcess s("conn_big_head");
    RawClient c(s.port());
    c.send("GET /health HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(70 << 10, 'a'));
    const std::string answer = c.read(3s);
    EXPECT_EQ(answer.rfind("HTTP/1.1 431", 0), 0u) << answer.substr(0, 200);
    EXPECT_EQ(body_of(answer)["error"]["code"], "head_too_large");
    EXPECT_EQ(s.get("/health").status, 200);
}

TEST(HttpConnections, ConnectionCapsAre503AndFreedOnClose) {
    for (const std::vector<std::string>& flags :
         {std::vector<std::string>{"--max-connections-per-client", "4"},
          std::vector<std::string>{"--max-connections", "4"}}) {
        ServerProcess s("conn_caps", flags);
        std::vector<std::unique_ptr<RawClient>> held;
        for (int i = 0; i < 4; ++i) {  // each answered once, so it is surely accepted and counted
            held.push_back(std::make_unique<RawClient>(s.port()));
            held.back()->send("GET /health HTTP/1.1\r\nHost: x\r\n\r\n");
            ASSERT_EQ(held.back()->read(1s).rfind("HTTP/1.1 200", 0), 0u) << flags[0] << " " << i;
        }
        RawClient over(s.port());
        over.send("GET /health HTTP/1.1\r\nHost: x\r\n\r\n");
        const std::string refused = over.read(2s);
        EXPECT_EQ(refused.rfind("HTTP/1.1 503", 0), 0u) << flags[0] << ": " << refused;
        EXPECT_EQ(body_of(refused)["error"]["code"], "too_many_connections") << refused;
        EXPECT_NE(refused.find("Retry-After: 1"), std::string::npos);
        held.clear();
        int status = 0;
        for (int i = 0; i < 50 && status != 200; ++i) {  // the closes are seen within moments
            std::this_thread::sleep_for(100ms);
            status = s.get("/health").status;
        }
        EXPECT_EQ(status, 200) << flags[0];
    }
}

TEST(HttpConnections, EventStreamsPerClientAreCappedWith429) {
    ServerProcess s("conn_streams", {"--allow-planner-command", "--max-streams-per-client", "2"});
    const json slow = {{"world", "exam_symbolic"},
                       {"planner", {{"command", "sleep 30; true {domain} {problem}"}, {"time_limit_s", 30}}}};
    const Response created = s.post("/missions", slow);
    ASSERT_EQ(created.status, 202) << created.body;
    const std::string request = "GET /missions/" + created.json()["id"].get<std::string>() +
                                "/events HTTP/1.1\r\nHost: x\r\nAccept: text/event-stream\r\n\r\n";
    RawClient first(s.port()), second(s.port()), third(s.port());
    first.send(request);
    second.send(request);
    EXPECT_EQ(first.read(1s).rfind("HTTP/1.1 200", 0), 0u);
    EXPECT_EQ(second.read(1s).rfind("HTTP/1.1 200", 0), 0u);
    third.send(request);
    const std::string refused = third.read(1s);
    EXPECT_EQ(refused.rfind("HTTP/1.1 429", 0), 0u) << refused;
    EXPECT_NE(refused.find("Retry-After"), std::string::npos);
    // The server still answers everything else while the two streams are open.
    EXPECT_EQ(s.get("/health").status, 200);
    EXPECT_EQ(
        s.post("/missions/" + created.json()["id"].get<std::string>() + "/cancel", json::object()).status,
        202);
}

}  // namespace
}  // namespace plansim::http_test
