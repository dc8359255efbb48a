// plansim-bench-http: the server's load figures on this machine, loopback.
//   1. GET /health with wrk -t2 -c50 -d10s: requests per second (target >= 20,000),
//      and again while 110 slow clients each send a header line a second.
//   2. 200 mission submissions from 50 concurrent clients: every one answered
//      202 or 503 (+Retry-After); every accepted one then ends (succeeded or
//      cancelled), none lost (the store lists exactly the accepted ones), none
//      run twice (one mission_finished event each); submission latency
//      percentiles (target p99 < 50 ms).
//   3. GET /missions/{id} with wrk -t2 -c50: requests per second (target >= 10,000).
//   4. The server's resident memory over 1,000 missions (target: flat, the
//      1,000th within 10 % of the 250th).
// It starts its own plansim-server (the one built beside it) on a free port
// with a fresh data folder; the missions are the symbolic exam reminder.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "tests/http/free_port.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;
using plansim::http_test::free_port;

pid_t spawn(std::vector<std::string> argv) {
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0)
        throw std::runtime_error("cannot start " + argv[0]);
    return pid;
}

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

double wrk(int port, const std::string& path, int seconds) {
    std::string cmd =
        "wrk -t2 -c50 -d" + std::to_string(seconds) + "s http://127.0.0.1:" + std::to_string(port) + path;
    FILE* out = popen(cmd.c_str(), "r");
    if (!out) throw std::runtime_error("cannot run wrk (apt-get install wrk)");
    std::string text;
    char buf[512];
    while (fgets(buf, sizeof buf, out)) text += buf;
    if (pclose(out) != 0) throw std::runtime_error("wrk failed:\n" + text);
    std::printf("%s", text.c_str());
    std::smatch m;
    if (!std::regex_search(text, m, std::regex(R"(Requests/sec:\s+([0-9.]+))")))
        throw std::runtime_error("no Requests/sec in wrk's output");
    return std::stod(m[1]);
}

struct Submission {
    int status = 0;
    double ms = 0;
    std::string id;
};

std::vector<Submission> submit_all(int port, int total, int clients) {
    std::vector<Submission> results(static_cast<std::size_t>(total));
    std::atomic<int> next{0};
    const std::string body = json({{"world", "exam_symbolic"}}).dump();
    std::vector<std::thread> threads;
    for (int c = 0; c < clients; ++c)
        threads.emplace_back([&] {
            httplib::Client client("127.0.0.1", port);
            client.set_tcp_nodelay(true);
            client.set_keep_alive(true);
            for (int i; (i = next.fetch_add(1)) < total;) {
                auto start = Clock::now();
                auto res = client.Post("/missions", body, "application/json");
                auto& r = results[static_cast<std::size_t>(i)];
                r.ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
                r.status = res ? res->status : 0;
                if (res && res->status == 202) r.id = json::parse(res->body)["id"];
            }
        });
    for (auto& t : threads) t.join();
    return results;
}

// Clients that send a request head a line a second and never finish it.
class SlowClients {
public:
    SlowClients(int port, int count) {
        for (int i = 0; i < count; ++i) {
            int fd = ::socket(AF_INET, SOCK_STREAM, 0);
            sockaddr_in addr{};
            addr.sin_family = AF_INET;
            addr.sin_port = htons(static_cast<std::uint16_t>(port));
            addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
            if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
                ::close(fd);
                continue;
            }
            fds_.push_back(fd);
            send(fd, "GET /health HTTP/1.1\r\n");
        }
        trickle_ = std::thread([this] {
            for (int line = 0; !stop_; ++line) {
                std::this_thread::sleep_for(std::chrono::seconds(1));
                for (int fd : fds_) send(fd, "X-Slow-" + std::to_string(line) + ": 1\r\n");
            }
        });
    }
    ~SlowClients() {
        stop_ = true;
        trickle_.join();
        for (int fd : fds_) ::close(fd);
    }
    std::size_t size() const { return fds_.size(); }

private:
    static void send(int fd, const std::string& text) { ::send(fd, text.data(), text.size(), MSG_NOSIGNAL); }
    std::vector<int> fds_;
    std::atomic<bool> stop_{false};
    std::thread trickle_;
};

// VmRSS of a process in MiB, from /proc.
double rss_mib(pid_t pid) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(status, line);)
        if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
    return 0;
}

int succeeded_total(httplib::Client& client) {
    auto res = client.Get("/missions?status=succeeded&limit=1");
    return res ? json::parse(res->body)["total"].get<int>() : -1;
}

// Submits `count` missions, retrying each refused one a little later, and
// waits until all have succeeded (the symbolic exam reminder always does).
void run_missions(int port, int count) {
    httplib::Client client("127.0.0.1", port);
    const std::string body = json({{"world", "exam_symbolic"}}).dump();
    const int target = succeeded_total(client) + count;
    for (int i = 0; i < count;) {
        auto res = client.Post("/missions", body, "application/json");
        if (res && res->status == 202)
            ++i;
        else
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    while (succeeded_total(client) < target) std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"plansim-bench-http: /health throughput and mission submission under load"};
    int seconds = 10, total = 200, clients = 50;
    std::string server = fs::path(PLANSIM_BINARY_DIR) / "server/plansim-server";
    app.add_option("--seconds", seconds, "wrk duration")->capture_default_str();
    app.add_option("--missions", total, "submissions")->capture_default_str();
    app.add_option("--clients", clients, "concurrent submitting clients")->capture_default_str();
    int rss_missions = 1000;
    app.add_option("--rss-missions", rss_missions, "missions the memory is followed over")
        ->check(CLI::Range(4, 100000))
        ->capture_default_str();
    app.add_option("--server", server, "plansim-server to start")->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    const int port = free_port();
    const fs::path data = fs::path(PLANSIM_BINARY_DIR) / "bench-http-data";
    fs::remove_all(data);
    pid_t pid = spawn({server, "--port", std::to_string(port), "--data", data.string(), "--worlds",
                       std::string(PLANSIM_SOURCE_DIR) + "/tests/mission/worlds", "--log-level", "warn"});
    httplib::Client probe("127.0.0.1", port);
    for (int i = 0; i < 100 && !probe.Get("/health"); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));

    int failures = 0;
    try {
        std::printf("== GET /health, wrk -t2 -c50 -d%ds\n", seconds);
        double rps = wrk(port, "/health", seconds);
        std::printf("health: %.0f requests/s (target >= 20000) %s\n\n", rps,
                    rps >= 20000 ? "ok" : "BELOW TARGET");
        failures += rps < 20000;
        {
            SlowClients slow(port, 110);
            std::printf("== GET /health again, while %zu clients send a header line a second\n", slow.size());
            const double with_slow = wrk(port, "/health", seconds);
            std::printf("health beside slow clients: %.0f requests/s (%.2f of the above)\n\n", with_slow,
                        with_slow / rps);
        }

        std::printf("== %d mission submissions from %d concurrent clients\n", total, clients);
        auto wall = Clock::now();
        auto results = submit_all(port, total, clients);
        double submit_s = std::chrono::duration<double>(Clock::now() - wall).count();
        std::map<int, int> by_status;
        std::vector<double> latencies;
        for (const auto& r : results) {
            ++by_status[r.status];
            latencies.push_back(r.ms);
        }
        int accepted = by_status[202], refused = by_status[503] + by_status[429];
        std::printf("answered: %d accepted (202), %d refused (503/429), %d other, in %.2f s\n", accepted,
                    refused, total - accepted - refused, submit_s);
        double p99 = percentile(latencies, 0.99);
        std::printf(
            "submission latency: p50 %.2f ms, p90 %.2f ms, p99 %.2f ms, max %.2f ms (target p99 < 50) %s\n",
            percentile(latencies, 0.5), percentile(latencies, 0.9), p99,
            *std::max_element(latencies.begin(), latencies.end()), p99 < 50 ? "ok" : "ABOVE TARGET");
        failures += (accepted + refused != total) + (p99 >= 50);

        // Every accepted mission must end, once.
        auto deadline = Clock::now() + std::chrono::seconds(120);
        int ended = 0, succeeded = 0, twice = 0;
        for (const auto& r : results) {
            if (r.id.empty()) continue;
            std::string status;
            while (Clock::now() < deadline) {
                auto res = probe.Get(("/missions/" + r.id).c_str());
                status = res ? json::parse(res->body)["status"].get<std::string>() : "";
                if (status == "succeeded" || status == "cancelled" || status == "failed") break;
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
            ended += status == "succeeded" || status == "cancelled";
            succeeded += status == "succeeded";
            auto ev = probe.Get(("/missions/" + r.id + "/events?limit=10000").c_str());
            int finished = 0;
            const json events = json::parse(ev->body)["events"];
            for (const auto& e : events) finished += e["type"] == "mission_finished";
            twice += finished != 1;
        }
        auto listed = json::parse(probe.Get("/missions?limit=1")->body)["total"].get<int>();
        double all_s = std::chrono::duration<double>(Clock::now() - wall).count();
        std::printf(
            "ended: %d of %d accepted (%d succeeded) in %.2f s; store lists %d; %d not finished exactly "
            "once\n",
            ended, accepted, succeeded, all_s, listed, twice);
        failures += (ended != accepted) + (listed != accepted) + (twice != 0);

        const std::string one = "/missions/" + results.front().id;
        std::printf("\n== GET %s, wrk -t2 -c50 -d%ds\n", one.c_str(), seconds);
        const double record_rps = wrk(port, one, seconds);
        std::printf("mission record: %.0f requests/s (target >= 10000) %s\n", record_rps,
                    record_rps >= 10000 ? "ok" : "BELOW TARGET");
        failures += record_rps < 10000;

        std::printf("\n== resident memory over %d missions\n", rss_missions);
        std::vector<double> rss;
        for (int done = 0; done < rss_missions; done += rss_missions / 4) {
            run_missions(port, rss_missions / 4);
            rss.push_back(rss_mib(pid));
            std::printf("after %d more missions: RSS %.1f MiB\n", done + rss_missions / 4, rss.back());
        }
        const double growth = rss.back() / rss.front() - 1;
        std::printf("RSS growth from the first quarter to the last: %.1f %% (target < 10 %%) %s\n",
                    growth * 100, growth < 0.10 ? "ok" : "ABOVE TARGET");
        failures += growth >= 0.10;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench failed: %s\n", e.what());
        failures += 1;
    }
    kill(pid, SIGTERM);
    waitpid(pid, nullptr, 0);
    std::printf("%s\n", failures == 0 ? "all targets met" : "SOME TARGETS MISSED");
    return failures == 0 ? 0 : 1;
}
