#include "tests/bench/child_run.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace plansim::bench {
namespace {

using Clock = std::chrono::steady_clock;

void write_all(int fd, const std::string& text) {
    size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return;  // the parent is gone: nobody to tell
        done += static_cast<size_t>(n);
    }
}

// AddressSanitizer reserves terabytes of address space for its shadow memory,
// so under it an address-space cap would fail every allocation: none there.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kCapAddressSpace = false;
#else
constexpr bool kCapAddressSpace = true;
#endif

[[noreturn]] void child_main(int fd, const std::function<std::string()>& work, size_t memory_limit_mb) {
    if (kCapAddressSpace && memory_limit_mb > 0) {
        const rlim_t bytes = static_cast<rlim_t>(memory_limit_mb) << 20;
        const rlimit limit{bytes, bytes};
        ::setrlimit(RLIMIT_AS, &limit);
    }
    std::string out;
    try {
        out = work();
    } catch (const std::exception& e) {
        out = std::string("error\t") + e.what() + "\n";
    } catch (...) {
        out = "error\tunknown exception\n";
    }
    write_all(fd, out);
    ::close(fd);
    ::_exit(0);
}

// Reads until end of file or the deadline; false when the deadline came first.
bool read_until(int fd, Clock::time_point deadline, std::string& out) {
    char buffer[1 << 16];
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
        if (left.count() <= 0) return false;
        pollfd p{fd, POLLIN, 0};
        const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
        if (ready < 0 && errno != EINTR) return true;
        if (ready <= 0) continue;
        const ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return true;
        out.append(buffer, static_cast<size_t>(n));
    }
}

void reap(pid_t pid, ChildOutcome& outcome) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    outcome.exited = WIFEXITED(status);
    if (outcome.exited) outcome.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) outcome.signal = WTERMSIG(status);
}

}  // namespace

ChildOutcome run_in_child(const std::function<std::string()>& work, double deadline_seconds,
                          size_t memory_limit_mb) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    std::fflush(nullptr);  // or the child would inherit, and never print, our buffered output
    const auto start = Clock::now();
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
        ::close(fds[0]);
        child_main(fds[1], work, memory_limit_mb);
    }
    ::close(fds[1]);
    ChildOutcome outcome;
    const auto deadline =
        start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(deadline_seconds));
    if (!read_until(fds[0], deadline, outcome.output)) {
        ::kill(pid, SIGKILL);
        outcome.killed = true;
    }
    ::close(fds[0]);
    reap(pid, outcome);
    outcome.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    if (outcome.killed) outcome.exited = false;
    return outcome;
}

std::string describe_end(const ChildOutcome& outcome) {
    if (outcome.killed) return "killed";
    if (outcome.signal != 0) return std::string("crashed (") + ::strsignal(outcome.signal) + ")";
    if (outcome.exited && outcome.exit_code != 0) return "exit " + std::to_string(outcome.exit_code);
    return "no_result";
}

}  // namespace plansim::bench
