#include "web_api/connection_park.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <optional>
#include <stdexcept>
#include <vector>

#include "web_api/error.hpp"

namespace plansim::web_api {

using Clock = std::chrono::steady_clock;

// How long a worker waits for a keep-alive client's next request before the
// connection goes back to the park: about the turnaround of a busy client.
constexpr int kLingerMs = 2;

struct ParkedConnection {
    int fd = -1;
    std::string client;  // the peer's address: the unit of the per-client limit
    int port = 0;
    std::string buffer;  // bytes read from the socket that cpp-httplib has not taken yet
    Clock::time_point deadline;
    bool request_started = false;  // a byte of the next request has arrived
    bool head_complete = false;
    std::size_t served = 0;  // requests answered on this connection
    bool admitted = false;   // counted against the limits
    // Refused and answered: what the client still sends is read and dropped
    // until it closes, so that closing does not reset the connection before
    // the client has read the answer.
    bool draining = false;
};

namespace {

// Admission runs on cpp-httplib's listening thread: it must not block it.
class AdmitInline : public httplib::TaskQueue {
public:
    void enqueue(std::function<void()> fn) override { fn(); }
    void shutdown() override {}
};

// What cpp-httplib reads a request from and writes its response to: the
// bytes the park buffered first, then the socket, all reads within the
// request's deadline (a chunked body arrives on the worker).
class ParkedStream : public httplib::Stream {
public:
    ParkedStream(ParkedConnection& c, Clock::time_point deadline, std::chrono::milliseconds io_timeout)
        : c_(c), deadline_(deadline), io_timeout_(io_timeout) {}

    bool is_readable() const override { return !c_.buffer.empty() || wait(POLLIN) > 0; }
    bool is_writable() const override { return wait(POLLOUT) > 0; }

    ssize_t read(char* ptr, size_t size) override {
        if (!c_.buffer.empty()) {
            const std::size_t n = std::min(size, c_.buffer.size());
            std::copy_n(c_.buffer.data(), n, ptr);
            c_.buffer.erase(0, n);
            return static_cast<ssize_t>(n);
        }
        if (wait(POLLIN) <= 0) return -1;
        return ::recv(c_.fd, ptr, size, 0);
    }

    ssize_t write(const char* ptr, size_t size) override {
        if (wait(POLLOUT) <= 0) return -1;
        return ::send(c_.fd, ptr, size, MSG_NOSIGNAL);
    }

    void get_remote_ip_and_port(std::string& ip, int& port) const override {
        ip = c_.client;
        port = c_.port;
    }

    void get_local_ip_and_port(std::string& ip, int& port) const override {
        sockaddr_storage addr{};
        socklen_t len = sizeof addr;
        if (::getsockname(c_.fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return;
        address_of(addr, ip, port);
    }

    socket_t socket() const override { return c_.fd; }

    static void address_of(const sockaddr_storage& addr, std::string& ip, int& port) {
        char text[INET6_ADDRSTRLEN] = {};
        if (addr.ss_family == AF_INET) {
            const auto& a = reinterpret_cast<const sockaddr_in&>(addr);
            ::inet_ntop(AF_INET, &a.sin_addr, text, sizeof text);
            port = ntohs(a.sin_port);
        } else if (addr.ss_family == AF_INET6) {
            const auto& a = reinterpret_cast<const sockaddr_in6&>(addr);
            ::inet_ntop(AF_INET6, &a.sin6_addr, text, sizeof text);
            port = ntohs(a.sin6_port);
        }
        ip = text;
    }

private:
    // poll() for `events`: reads are bounded by the request's deadline too.
    int wait(short events) const {
        auto timeout = io_timeout_;
        if (events == POLLIN)
            timeout = std::min(
                timeout, std::chrono::duration_cast<std::chrono::milliseconds>(deadline_ - Clock::now()));
        if (timeout.count() <= 0) return 0;
        pollfd p{c_.fd, events, 0};
        const int r = ::poll(&p, 1, static_cast<int>(timeout.count()));
        if (r > 0 && (p.revents & (POLLERR | POLLNVAL))) return -1;
        return r;
    }

    ParkedConnection& c_;
    Clock::time_point deadline_;
    std::chrono::milliseconds io_timeout_;
};

std::string lower(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    return out;
}

// The value of header `name` (lower case) in a request head, if present.
std::optional<std::string> header_value(const std::string& head_lower, const std::string& name) {
    const std::size_t at = head_lower.find("\r\n" + name + ":");
    if (at == std::string::npos) return std::nullopt;
    std::size_t begin = at + name.size() + 3;
    const std::size_t end = head_lower.find("\r\n", begin);
    while (begin < end && (head_lower[begin] == ' ' || head_lower[begin] == '\t')) ++begin;
    std::size_t last = end;
    while (last > begin && (head_lower[last - 1] == ' ' || head_lower[last - 1] == '\t')) --last;
    return head_lower.substr(begin, last - begin);
}

const char* reason_phrase(int status) {
    switch (status) {
        case 408: return "Request Timeout";
        case 431: return "Request Header Fields Too Large";
        default: return "Service Unavailable";
    }
}

}  // namespace

ParkingServer::ParkingServer(ConnectionLimits limits, std::size_t workers)
    : limits_(limits),
      pool_(std::make_unique<httplib::ThreadPool>(workers)),
      epoll_(::epoll_create1(EPOLL_CLOEXEC)) {
    if (epoll_ < 0) throw std::runtime_error("epoll_create1 failed");
    new_task_queue = [] { return new AdmitInline; };
    park_thread_ = std::thread([this] { run_park(); });
}

std::chrono::milliseconds ParkingServer::duration(double seconds) {
    return std::chrono::milliseconds(static_cast<std::int64_t>(seconds * 1000));
}

ParkingServer::~ParkingServer() {
    close_connections();
    ::close(epoll_);
}

void ParkingServer::close_connections() {
    if (closing_.exchange(true)) return;
    park_thread_.join();
    std::unordered_map<int, std::unique_ptr<ParkedConnection>> parked;
    {
        std::lock_guard lock(mutex_);
        parked.swap(parked_);
    }
    for (auto& [fd, c] : parked) close_connection(std::move(c));
    // Requests in progress (event streams among them) end on their own:
    // the API's stopping flag is set before this is called.
    pool_->shutdown();
}

std::size_t ParkingServer::open_connections() const {
    std::lock_guard lock(mutex_);
    return open_;
}

bool ParkingServer::process_and_close_socket(socket_t sock) {
    sockaddr_storage addr{};
    socklen_t len = sizeof addr;
    auto c = std::make_unique<ParkedConnection>();
    c->fd = sock;
    if (::getpeername(sock, reinterpret_cast<sockaddr*>(&addr), &len) == 0)
        ParkedStream::address_of(addr, c->client, c->port);
    ::fcntl(sock, F_SETFL, ::fcntl(sock, F_GETFL) | O_NONBLOCK);
    const int one = 1;
    ::setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    const std::string refusal = admit(*c);
    if (!refusal.empty()) {
        refuse(std::move(c), 503, "too_many_connections", refusal);
        return false;
    }
    c->deadline = Clock::now() + duration(limits_.head_timeout_s);
    park(std::move(c));
    return true;
}

// Counts the connection against the limits, or says which one it is over.
std::string ParkingServer::admit(ParkedConnection& c) {
    std::lock_guard lock(mutex_);
    if (closing_) return "the server is stopping";
    if (open_ >= limits_.max_connections)
        return "the server has " + std::to_string(open_) + " connections open, its limit";
    const auto client = per_client_.find(c.client);
    if (client != per_client_.end() && client->second >= limits_.max_per_client)
        return c.client + " has " + std::to_string(client->second) +
               " connections open, the limit per client";
    ++open_;
    ++per_client_[c.client];
    c.admitted = true;
    return "";
}

void ParkingServer::park(std::unique_ptr<ParkedConnection> c) {
    if (closing_) return close_connection(std::move(c));
    if (!c->draining && !c->head_complete && c->buffer.find("\r\n\r\n") == std::string::npos &&
        c->buffer.size() > limits_.max_head_bytes)
        return refuse(
            std::move(c), 431, "head_too_large",
            "the request line and headers are over " + std::to_string(limits_.max_head_bytes) + " bytes");
    if (!c->draining && request_complete(*c)) {
        ParkedConnection* raw = c.release();  // std::function needs a copyable job
        pool_->enqueue([this, raw] { serve(std::unique_ptr<ParkedConnection>(raw)); });
        return;
    }
    const int fd = c->fd;
    std::unique_lock lock(mutex_);
    if (closing_) {  // close_connections() has taken the parked ones already
        lock.unlock();
        return close_connection(std::move(c));
    }
    parked_[fd] = std::move(c);
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLRDHUP;
    ev.data.fd = fd;
    ::epoll_ctl(epoll_, EPOLL_CTL_ADD, fd, &ev);
}

void ParkingServer::run_park() {
    std::vector<epoll_event> events(64);
    auto last_scan = Clock::now();
    while (!closing_) {
        const int n = ::epoll_wait(epoll_, events.data(), static_cast<int>(events.size()), 100);
        for (int i = 0; i < n; ++i) on_readable(events[i].data.fd);
        if (Clock::now() - last_scan >= std::chrono::milliseconds(100)) {
            expire_deadlines();
            last_scan = Clock::now();
        }
    }
}

void ParkingServer::on_readable(int fd) {
    std::unique_ptr<ParkedConnection> c;
    {
        std::lock_guard lock(mutex_);
        auto it = parked_.find(fd);
        if (it == parked_.end()) return;
        c = std::move(it->second);
        parked_.erase(it);
        ::epoll_ctl(epoll_, EPOLL_CTL_DEL, fd, nullptr);
    }
    if (!read_available(*c)) return close_connection(std::move(c));
    park(std::move(c));
}

// Reads what the socket holds into the buffer (a draining connection drops
// it). False when the client closed or the socket failed, unless a whole
// request arrived before the close: that one is still answered.
bool ParkingServer::read_available(ParkedConnection& c) {
    const std::size_t cap = limits_.max_head_bytes + limits_.max_body_bytes;
    char chunk[16384];
    while (c.buffer.size() < cap) {
        const ssize_t got = ::recv(c.fd, chunk, sizeof chunk, 0);
        if (got > 0 && c.draining) continue;
        if (got > 0) {
            if (!c.request_started) {
                c.request_started = true;
                c.deadline = Clock::now() + duration(limits_.head_timeout_s);
            }
            c.buffer.append(chunk, static_cast<std::size_t>(got));
            continue;
        }
        if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
        if (got < 0 && errno == EINTR) continue;
        return got == 0 && !c.draining && request_complete(c);
    }
    return true;
}

// True when the buffer holds a whole request head and, when the head gives
// a Content-Length the park may buffer, the whole body. A chunked body, or
// a length that is refused, goes to cpp-httplib (and the API's checks) after
// the head.
bool ParkingServer::request_complete(ParkedConnection& c) {
    const std::size_t head_end = c.buffer.find("\r\n\r\n");
    if (head_end == std::string::npos) return false;
    if (!c.head_complete) {
        c.head_complete = true;
        c.deadline = Clock::now() + duration(limits_.body_timeout_s);
    }
    const std::string head = lower(std::string_view(c.buffer).substr(0, head_end + 2));
    if (header_value(head, "transfer-encoding")) return true;
    const auto length = header_value(head, "content-length");
    if (!length) return true;
    std::size_t n = 0;
    const auto [end, ec] = std::from_chars(length->data(), length->data() + length->size(), n);
    if (ec != std::errc() || end != length->data() + length->size() || n > limits_.max_body_bytes)
        return true;
    return c.buffer.size() >= head_end + 4 + n;
}

void ParkingServer::expire_deadlines() {
    const auto now = Clock::now();
    std::vector<std::unique_ptr<ParkedConnection>> expired;
    {
        std::lock_guard lock(mutex_);
        for (auto it = parked_.begin(); it != parked_.end();) {
            if (it->second->deadline > now) {
                ++it;
                continue;
            }
            ::epoll_ctl(epoll_, EPOLL_CTL_DEL, it->first, nullptr);
            expired.push_back(std::move(it->second));
            it = parked_.erase(it);
        }
    }
    for (auto& c : expired) {
        // An idle connection is closed without a word; a request cut short is told why.
        if (c->draining || !c->request_started) {
            close_connection(std::move(c));
            continue;
        }
        const auto timeout = duration(c->head_complete ? limits_.body_timeout_s : limits_.head_timeout_s);
        const std::string message = std::string(c->head_complete ? "the body" : "the request head") +
                                    " did not arrive within " + std::to_string(timeout.count()) + " ms";
        refuse(std::move(c), 408, "request_timeout", message);
    }
}

void ParkingServer::serve(std::unique_ptr<ParkedConnection> c) {
    while (answer(*c)) {
        if (request_complete(*c)) continue;  // pipelined
        if (!linger(*c)) break;              // the client closed
        if (!request_complete(*c)) return park(std::move(c));
    }
    close_connection(std::move(c));
}

// Answers one request; false when the connection closes after it.
bool ParkingServer::answer(ParkedConnection& c) {
    const auto io_timeout = std::chrono::milliseconds(read_timeout_sec_ * 1000 + read_timeout_usec_ / 1000);
    ParkedStream stream(c, Clock::now() + duration(limits_.body_timeout_s), io_timeout);
    const bool last = closing_ || c.served + 1 >= keep_alive_max_count_;
    bool connection_closed = false;
    const bool ok = process_request(stream, last, connection_closed, nullptr);
    ++c.served;
    c.request_started = !c.buffer.empty();
    c.head_complete = false;
    c.deadline = Clock::now() + duration(c.request_started ? limits_.head_timeout_s : limits_.idle_timeout_s);
    return ok && !last && !connection_closed && !closing_;
}

// A busy client sends its next request as soon as it has read the answer:
// waiting a moment for it on the worker saves handing the connection to the
// park and back, two thread wake-ups a request. False when the client closed.
bool ParkingServer::linger(ParkedConnection& c) {
    pollfd p{c.fd, POLLIN, 0};
    if (::poll(&p, 1, kLingerMs) <= 0) return true;
    return read_available(c);
}

// A short answer written straight to the socket, for connections that never
// reach cpp-httplib (best effort: the socket does not block); the connection
// then drains for a second before it is closed.
void ParkingServer::refuse(std::unique_ptr<ParkedConnection> c, int status, const std::string& code,
                           const std::string& message) {
    const std::string body = error_body(code, message).dump();
    std::string response =
        "HTTP/1.1 " + std::to_string(status) + " " + reason_phrase(status) +
        "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
        "\r\nConnection: close\r\n";
    if (status == 503) response += "Retry-After: 1\r\n";
    response += "\r\n" + body;
    ::send(c->fd, response.data(), response.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    ::shutdown(c->fd, SHUT_WR);
    c->draining = true;
    c->buffer.clear();
    c->deadline = Clock::now() + std::chrono::seconds(1);
    park(std::move(c));
}

void ParkingServer::close_connection(std::unique_ptr<ParkedConnection> c) {
    ::shutdown(c->fd, SHUT_RDWR);
    ::close(c->fd);
    if (!c->admitted) return;
    std::lock_guard lock(mutex_);
    --open_;
    if (--per_client_[c->client] == 0) per_client_.erase(c->client);
}

}  // namespace plansim::web_api
