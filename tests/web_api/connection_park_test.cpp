// The connection park in-process, with routes of its own: it needs
// cpp-httplib and nothing else of the server, so the planning-only sanitizer
// build (scripts/sanitize.sh) runs these under ASan+UBSan too. They load the
// code the server tests cannot reach as hard: many keep-alive clients at
// once (the hand-overs between park and workers), bodies in pieces, streams
// open while the server stops.
#include "web_api/connection_park.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "tests/http/raw_client.hpp"

namespace plansim::web_api {
namespace {

using http_test::RawClient;
using namespace std::chrono_literals;

class Park : public ::testing::Test {
protected:
    void start(ConnectionLimits limits, std::size_t workers = 4) {
        server_ = std::make_unique<ParkingServer>(limits, workers);
        server_->Get("/hello", [](const httplib::Request& req, httplib::Response& res) {
            res.set_content("hello " + req.remote_addr, "text/plain");
        });
        server_->Post("/echo", [](const httplib::Request& req, httplib::Response& res) {
            res.set_content(req.body, "application/octet-stream");
        });
        server_->Get("/stream", [this](const httplib::Request&, httplib::Response& res) {
            res.set_chunked_content_provider("text/plain", [this](size_t, httplib::DataSink& sink) {
                if (stopping_) {
                    sink.done();
                    return true;
                }
                std::this_thread::sleep_for(10ms);
                return sink.write("tick\n", 5);
            });
        });
        port_ = server_->bind_to_any_port("127.0.0.1");
        ASSERT_GT(port_, 0);
        listener_ = std::thread([this] { server_->listen_after_bind(); });
    }
    void TearDown() override {
        if (!server_) return;
        stopping_ = true;
        server_->stop();
        listener_.join();
        server_->close_connections();
        EXPECT_EQ(server_->open_connections(), 0u);
    }

    std::unique_ptr<ParkingServer> server_;
    std::thread listener_;
    std::atomic<bool> stopping_{false};
    int port_ = 0;
};

TEST_F(Park, ManyKeepAliveClientsAreAllAnsweredInOrder) {
    start({}, 3);
    std::atomic<int> wrong{0};
    std::vector<std::thread> clients;
    for (int c = 0; c < 12; ++c)
        clients.emplace_back([&, c] {
            httplib::Client client("127.0.0.1", port_);
            client.set_keep_alive(true);
            client.set_tcp_nodelay(true);  // else Nagle holds the body behind the head
            for (int i = 0; i < 150; ++i) {
                const std::string body =
                    std::to_string(c) + ":" + std::to_string(i) + std::string(i * 7, 'x');
                auto res = client.Post("/echo", body, "text/plain");
                if (!res || res->status != 200 || res->body != body) ++wrong;
            }
        });
    for (auto& t : clients) t.join();
    EXPECT_EQ(wrong, 0);
}

TEST_F(Park, ABodyInPiecesAndPipelinedRequestsAreServed) {
    start({});
    const std::string body(300000, 'b');
    RawClient c(port_);
    c.send("POST /echo HTTP/1.1\r\nHost: x\r\nContent-Length: " + std::to_string(body.size()) + "\r\n\r\n");
    for (std::size_t at = 0; at < body.size(); at += 100000) {
        std::this_thread::sleep_for(50ms);
        c.send(body.substr(at, 100000));
    }
    c.send(
        "GET /hello HTTP/1.1\r\nHost: x\r\n\r\nGET /hello HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    const std::string answers = c.read(5s);
    EXPECT_NE(answers.find(body), std::string::npos);
    EXPECT_NE(answers.find("hello 127.0.0.1"), std::string::npos);
    EXPECT_NE(answers.rfind("hello 127.0.0.1"), answers.find("hello 127.0.0.1"));
    EXPECT_TRUE(c.closed());
}

TEST_F(Park, DeadlinesAndCapsAreAnsweredAndCounted) {
    ConnectionLimits limits;
    limits.head_timeout_s = 0.3;
    limits.max_per_client = 3;
    start(limits);
    RawClient slow(port_), idle(port_), third(port_);
    slow.send("GET /hello HTTP/1.1\r\n");
    std::this_thread::sleep_for(100ms);
    RawClient over(port_);
    EXPECT_EQ(over.read(1s).rfind("HTTP/1.1 503", 0), 0u);
    EXPECT_EQ(server_->open_connections(), 3u);
    EXPECT_EQ(slow.read(2s).rfind("HTTP/1.1 408", 0), 0u);
    // The one that never sent a byte is closed without a word.
    EXPECT_EQ(idle.read(2s), "");
    EXPECT_TRUE(idle.closed());
    for (int i = 0; i < 50 && server_->open_connections() > 0; ++i) std::this_thread::sleep_for(20ms);
    EXPECT_EQ(server_->open_connections(), 0u);
}

TEST_F(Park, StoppingWithStreamsAndParkedConnectionsOpenEndsThemAll) {
    start({});
    std::vector<std::unique_ptr<RawClient>> open;
    for (int i = 0; i < 5; ++i) {
        open.push_back(std::make_unique<RawClient>(port_));
        open.back()->send("GET /stream HTTP/1.1\r\nHost: x\r\n\r\n");
        open.push_back(std::make_unique<RawClient>(port_));
        open.back()->send("GET /hel");
    }
    std::this_thread::sleep_for(200ms);
    EXPECT_NE(open.front()->read(200ms).find("tick"), std::string::npos);
    // TearDown stops the server with all ten open and checks none is left.
}

}  // namespace
}  // namespace plansim::web_api
