// Slow and idle clients must not hold the threads that serve requests.
// cpp-httplib gives each connection a thread from accept to close, so a
// hundred clients sending a header line every few seconds, or keep-alive
// connections left open, starve everyone else. Here a connection waits in
// the park (one epoll thread, no worker) until a whole request has arrived:
// its head, and its body when the head declares a length. Only then does a
// worker run it through cpp-httplib's request processing; after the
// response the connection goes back to the park for the next request.
//
// The park enforces the ConnectionLimits. It hooks in where cpp-httplib 0.11
// leaves room: the virtual that takes each accepted socket, and the protected
// process_request() that reads and answers one request from any Stream.
// Internal to web_api/: only its .cpp files include it (and httplib.h).
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>

#include <httplib.h>

#include "web_api/connection_limits.hpp"

namespace plansim::web_api {

struct ParkedConnection;

class ParkingServer : public httplib::Server {
public:
    ParkingServer(ConnectionLimits limits, std::size_t workers);
    ~ParkingServer() override;

    // Stops the park and the workers (after their requests); call after stop().
    void close_connections();
    std::size_t open_connections() const;

private:
    // cpp-httplib calls this on its listening thread for each accepted
    // socket: admission happens here, the request later on a worker.
    bool process_and_close_socket(socket_t sock) override;

    std::string admit(ParkedConnection& connection);
    void park(std::unique_ptr<ParkedConnection> connection);
    void run_park();
    void on_readable(int fd);
    void expire_deadlines();
    bool read_available(ParkedConnection& connection);
    void serve(std::unique_ptr<ParkedConnection> connection);
    bool answer(ParkedConnection& connection);
    bool linger(ParkedConnection& connection);
    void refuse(std::unique_ptr<ParkedConnection> connection, int status, const std::string& code,
                const std::string& message);
    void close_connection(std::unique_ptr<ParkedConnection> connection);
    bool request_complete(ParkedConnection& connection);
    static std::chrono::milliseconds duration(double seconds);

    ConnectionLimits limits_;
    std::unique_ptr<httplib::ThreadPool> pool_;
    int epoll_ = -1;
    std::atomic<bool> closing_{false};
    std::thread park_thread_;

    mutable std::mutex mutex_;  // guards the maps below
    std::unordered_map<int, std::unique_ptr<ParkedConnection>> parked_;
    std::unordered_map<std::string, std::size_t> per_client_;
    std::size_t open_ = 0;
};

}  // namespace plansim::web_api
