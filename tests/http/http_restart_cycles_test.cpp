// Issue 14: over 10 SIGKILL/restart cycles under load, every acknowledged
// mission is kept and every event a client has read is served again, the
// same. Load is four clients submitting missions as fast as the server takes
// them; the kill comes at a different moment of each cycle.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>

#include "server/store/mission_store.hpp"
#include "tests/http/server_process.hpp"

namespace plansim::http_test {
namespace {

using nlohmann::json;

// Clients submitting missions until stopped; the ids the server answered 202 for.
class SubmissionLoad {
public:
    SubmissionLoad(int port, int clients) {
        for (int i = 0; i < clients; ++i)
            threads_.emplace_back([this, port] {
                httplib::Client client("127.0.0.1", port);
                client.set_connection_timeout(1);
                const std::string body = json({{"world", "exam_symbolic"}}).dump();
                while (!stop_) {
                    auto res = client.Post("/missions", body, "application/json");
                    if (res && res->status == 202) {
                        std::lock_guard lock(mutex_);
                        acknowledged_.insert(json::parse(res->body)["id"].get<std::string>());
                    }
                    if (!res) std::this_thread::sleep_for(std::chrono::milliseconds(20));
                }
            });
    }
    std::set<std::string> stop() {
        stop_ = true;
        for (auto& t : threads_) t.join();
        return acknowledged_;
    }

private:
    std::atomic<bool> stop_{false};
    std::vector<std::thread> threads_;
    std::mutex mutex_;
    std::set<std::string> acknowledged_;
};

// The checks read hundreds of records a cycle: one keep-alive client, not a curl each.
struct Reader {
    explicit Reader(const ServerProcess& s) : client("127.0.0.1", s.port()) {}
    int status(const std::string& path) {
        auto res = client.Get(path);
        return res ? res->status : 0;
    }
    json get(const std::string& path) {
        auto res = client.Get(path);
        return res && res->status == 200 ? json::parse(res->body) : json();
    }
    json events_of(const std::string& id) { return get("/missions/" + id + "/events?limit=10000")["events"]; }
    json all_missions() {
        json all = json::array();
        for (int offset = 0;; offset += 1000) {
            const json page = get("/missions?limit=1000&offset=" + std::to_string(offset))["missions"];
            for (const json& m : page) all.push_back(m);
            if (page.size() < 1000) return all;
        }
    }
    httplib::Client client;
};

TEST(HttpRestart, TenSigkillCyclesUnderLoadKeepEveryAcknowledgedMissionAndEvent) {
    ServerProcess s("restart_cycles", {"--workers", "2", "--queue", "20"});
    std::set<std::string> acknowledged;
    std::map<std::string, json> seen;  // final missions' events, as a client read them
    for (int cycle = 0; cycle < 10; ++cycle) {
        SubmissionLoad load(s.port(), 4);
        std::this_thread::sleep_for(std::chrono::milliseconds(300 + 70 * cycle));
        s.stop(SIGKILL);
        const std::set<std::string> answered = load.stop();
        acknowledged.insert(answered.begin(), answered.end());
        s.start();

        Reader read(s);
        for (const std::string& id : acknowledged)
            ASSERT_EQ(read.status("/missions/" + id), 200) << "cycle " << cycle << ": " << id << " lost";
        for (const auto& [id, events] : seen)
            ASSERT_EQ(read.events_of(id), events) << "cycle " << cycle << ": " << id << "'s events changed";
        for (const json& m : read.all_missions()) {
            const std::string id = m["id"];
            if (!seen.count(id) && server::is_final_status(m["status"])) seen[id] = read.events_of(id);
        }
    }
    std::printf("10 SIGKILL cycles: %zu missions acknowledged, %zu final ones' events compared\n",
                acknowledged.size(), seen.size());
    EXPECT_GT(acknowledged.size(), 20u);
    EXPECT_GT(seen.size(), 10u);
    // Every final mission has exactly one mission_finished, killed ones too.
    for (const auto& [id, events] : seen) {
        int finished = 0;
        for (const json& e : events) finished += e["type"] == "mission_finished";
        EXPECT_EQ(finished, 1) << id;
    }
}

}  // namespace
}  // namespace plansim::http_test
