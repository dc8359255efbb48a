// The HTTP tests drive the real plansim-server, as users do: the binary is
// started on a free loopback port with its own data folder, and every request
// is made with curl. Each JSON response can be checked against the OpenAPI
// document the server serves.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/http/free_port.hpp"
#include "web_api/schema_check.hpp"

extern char** environ;

namespace plansim::http_test {

namespace fs = std::filesystem;

inline std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

// Runs argv[0] with argv, waits; returns its exit status.
inline int run(const std::vector<std::string>& argv) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0)
        throw std::runtime_error("cannot start " + argv[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A video's length in seconds, as ffprobe reads it; -1 when it cannot.
inline double ffprobe_duration(const fs::path& video) {
    std::string cmd = "ffprobe -v error -show_entries format=duration -of csv=p=0 '" + video.string() + "'";
    FILE* out = popen(cmd.c_str(), "r");
    char buf[128] = {0};
    if (!out || !fgets(buf, sizeof buf, out)) return -1;
    pclose(out);
    return std::atof(buf);
}

struct Response {
    int status = 0;
    std::map<std::string, std::string> headers;  // lower-case names
    std::string body;
    nlohmann::json json() const { return nlohmann::json::parse(body); }
    std::string header(const std::string& name) const {
        auto it = headers.find(name);
        return it == headers.end() ? "" : it->second;
    }
};

class ServerProcess {
public:
    // `extra` flags after the defaults (free port, own data folder, the test worlds).
    // The folder is per process too: ctest -j runs the cases of one file at once.
    explicit ServerProcess(const std::string& name, std::vector<std::string> extra = {})
        : dir_(fs::path(PLANSIM_BINARY_DIR) / "test-artifacts/http" /
               (name + "-" + std::to_string(getpid()))),
          extra_(std::move(extra)) {
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        start();
    }
    ~ServerProcess() {
        stop(SIGTERM);
        if (!::testing::Test::HasFailure()) fs::remove_all(dir_);  // kept for a look when a test failed
    }

    void start() {
        port_ = free_port();
        std::vector<std::string> argv = {std::string(PLANSIM_BINARY_DIR) + "/server/plansim-server",
                                         "--port",
                                         std::to_string(port_),
                                         "--worlds",
                                         std::string(PLANSIM_SOURCE_DIR) + "/assets/worlds",
                                         "--worlds",
                                         std::string(PLANSIM_SOURCE_DIR) + "/tests/mission/worlds",
                                         "--log-level",
                                         "warn"};
        // A test's own --data (a small file system, say) replaces the folder here.
        if (std::find(extra_.begin(), extra_.end(), "--data") == extra_.end())
            argv.insert(argv.end(), {"--data", data_dir().string()});
        argv.insert(argv.end(), extra_.begin(), extra_.end());
        std::vector<char*> args;
        for (auto& a : argv) args.push_back(a.data());
        args.push_back(nullptr);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        std::string log = (dir_ / "server.log").string();
        posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
        if (posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ) != 0)
            throw std::runtime_error("cannot start plansim-server");
        posix_spawn_file_actions_destroy(&actions);
        for (int i = 0; i < 100; ++i) {
            if (get("/health").status == 200) return;
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        throw std::runtime_error("plansim-server did not answer /health; see " + log);
    }

    // The server again on the same data, with other flags (after stop()).
    void start(std::vector<std::string> extra) {
        extra_ = std::move(extra);
        start();
    }

    fs::path data_dir() const {
        auto flag = std::find(extra_.begin(), extra_.end(), "--data");
        return flag != extra_.end() && flag + 1 != extra_.end() ? fs::path(flag[1]) : dir_ / "data";
    }

    // SIGTERM (graceful) or SIGKILL; returns the exit status (-1 when killed).
    int stop(int signal) {
        if (pid_ <= 0) return 0;
        ::kill(pid_, signal);
        int status = 0;
        waitpid(pid_, &status, 0);
        pid_ = 0;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }

    std::string url(const std::string& path) const {
        return "http://127.0.0.1:" + std::to_string(port_) + path;
    }
    int port() const { return port_; }
    const fs::path& dir() const { return dir_; }

    // curl -s with `args` before the URL; the body is written to a file, so
    // binary bodies (PNG, MP4) come back whole.
    Response curl(const std::string& path, std::vector<std::string> args = {}) const {
        static int counter = 0;
        fs::path base = dir_ / ("curl" + std::to_string(++counter));
        std::vector<std::string> argv = {
            "curl", "-s", "-o", base.string() + ".body", "-D", base.string() + ".head", "--max-time", "60"};
        argv.insert(argv.end(), args.begin(), args.end());
        argv.push_back(url(path));
        run(argv);
        Response r;
        r.body = read_file(base.string() + ".body");
        std::istringstream head(read_file(base.string() + ".head"));
        std::string line;
        while (std::getline(head, line)) {
            if (!line.empty() && line.back() == '\r') line.pop_back();
            if (line.rfind("HTTP/", 0) == 0) {
                r.status = std::stoi(line.substr(line.find(' ') + 1, 3));
                r.headers.clear();
            } else if (auto colon = line.find(':'); colon != std::string::npos) {
                std::string name = line.substr(0, colon);
                for (auto& c : name) c = static_cast<char>(std::tolower(c));
                r.headers[name] = line.substr(line.find_first_not_of(' ', colon + 1));
            }
        }
        fs::remove(base.string() + ".body");
        fs::remove(base.string() + ".head");
        return r;
    }

    Response get(const std::string& path, std::vector<std::string> args = {}) const {
        return curl(path, std::move(args));
    }
    // POST (or `method`) of a JSON body.
    Response send(const std::string& method, const std::string& path, const nlohmann::json& body) const {
        fs::path file = dir_ / "request.json";
        std::ofstream(file) << body.dump();
        return curl(path, {"-X", method, "-H", "Content-Type: application/json", "--data-binary",
                           "@" + file.string()});
    }
    Response post(const std::string& path, const nlohmann::json& body) const {
        return send("POST", path, body);
    }

private:
    fs::path dir_;
    std::vector<std::string> extra_;
    int port_ = 0;
    pid_t pid_ = 0;
};

// The document the server serves, to check responses against.
inline const web_api::OpenApiDocument& openapi() {
    static const web_api::OpenApiDocument doc(
        nlohmann::json::parse(read_file(fs::path(PLANSIM_SOURCE_DIR) / "web_api/openapi.json")));
    return doc;
}

// Asserts that `r` is documented and, when JSON, conforms to its schema.
inline void expect_conforms(const std::string& method, const std::string& path, const Response& r) {
    std::string type = r.header("content-type");
    type = type.substr(0, type.find(';'));
    nlohmann::json body = nullptr;
    if (type == "application/json") {
        body = nlohmann::json::parse(r.body, nullptr, false);
        ASSERT_FALSE(body.is_discarded()) << method << " " << path << ": not JSON: " << r.body;
    }
    std::string bare = path.substr(0, path.find('?'));
    auto faults = openapi().check_response(method, bare, r.status, type.empty() ? "none" : type, body);
    if (type.empty() && r.status < 300) faults.clear();  // a documented body-less answer
    for (const auto& f : faults) ADD_FAILURE() << f << "\n  body: " << r.body.substr(0, 400);
}

inline std::string pddl(const std::string& name) {
    return read_file(fs::path(PLANSIM_SOURCE_DIR) / "pddl/exam_reminder" / name);
}

}  // namespace plansim::http_test
