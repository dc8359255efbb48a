#include "planning/planner/external_planner.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "planning/pddl/error.hpp"
#include "planning/pddl/parser.hpp"
#include "planning/pddl/printer.hpp"
#include "planning/plan/plan.hpp"
#include "planning/validation/validator.hpp"

extern char** environ;

namespace plansim::planner {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A plan is a few kilobytes; a planner that prints more than this is broken,
// and keeping it all would let it exhaust our memory instead.
constexpr size_t kMaxStdout = size_t{64} << 20;
// Of stderr only the end is reported.
constexpr size_t kStderrTail = 2000;
constexpr size_t kStderrKeep = 64 << 10;
// After the command exits, how long its leftovers may keep the pipes open.
constexpr auto kExitGrace = std::chrono::milliseconds(500);
// How often a waiting run looks at the cancel flag.
constexpr auto kTick = std::chrono::milliseconds(20);

std::string errno_text(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

// A private directory for one run, removed with everything the planner left in it.
class TempDir {
public:
    TempDir() {
        std::string pattern = (fs::temp_directory_path() / "plansim-planner-XXXXXX").string();
        if (!::mkdtemp(pattern.data())) throw std::runtime_error(errno_text("mkdtemp"));
        path_ = pattern;
    }
    ~TempDir() {
        std::error_code ignored;
        fs::remove_all(path_, ignored);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::string& path() const { return path_; }
    std::string file(const std::string& name) const { return (fs::path(path_) / name).string(); }

private:
    std::string path_;
};

void write_file(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + path);
}

class Fd {
public:
    explicit Fd(int fd = -1) : fd_(fd) {}
    ~Fd() { reset(); }
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    int get() const { return fd_; }
    void adopt(int fd) {
        reset();
        fd_ = fd;
    }
    void reset() {
        if (fd_ >= 0) ::close(fd_);
        fd_ = -1;
    }

private:
    int fd_;
};

// A process started with stdin, stdout or stderr closed gets those numbers
// from pipe() and open(); the child's dup2 onto 0, 1 and 2 would then
// overwrite one descriptor with another. Moved to 3 or above, they cannot clash.
int above_stdio(int fd) {
    if (fd < 0 || fd > 2) return fd;
    const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, 3);
    ::close(fd);
    return moved;
}

struct RunOutcome {
    std::string out, err;
    bool out_overflow = false;
    bool timed_out = false, cancelled = false;
    int exit_code = -1;  // when it exited normally
    int signal = 0;      // when a signal ended it
    double seconds = 0.0;
};

// The running command: /bin/sh -c in its own process group, so that the
// planner and whatever it starts can be killed together.
class Child {
public:
    Child(const std::string& command, const std::string& cwd) {
        int out[2], err[2];
        if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error(errno_text("pipe"));
        out_read_.adopt(out[0]);
        Fd out_write(above_stdio(out[1]));
        if (::pipe2(err, O_CLOEXEC) != 0) throw std::runtime_error(errno_text("pipe"));
        err_read_.adopt(err[0]);
        Fd err_write(above_stdio(err[1]));
        Fd null_in(above_stdio(::open("/dev/null", O_RDONLY | O_CLOEXEC)));
        if (null_in.get() < 0) throw std::runtime_error(errno_text("/dev/null"));
        // Everything the child needs is made before fork: between fork and
        // exec a multi-threaded process may only make async-signal-safe calls.
        std::string cmd = command;
        char sh[] = "sh", dash_c[] = "-c";
        char* argv[] = {sh, dash_c, cmd.data(), nullptr};
        pid_ = ::fork();
        if (pid_ < 0) throw std::runtime_error(errno_text("fork"));
        if (pid_ == 0) exec_child(argv, cwd.c_str(), null_in.get(), out_write.get(), err_write.get());
        ::setpgid(pid_, pid_);  // also here: the kill must not race the child's own call
    }
    ~Child() {
        if (pid_ > 0 && !reaped_) {
            kill_group();
            int status = 0;
            ::waitpid(pid_, &status, 0);
        }
    }
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;

    // Both pipes read to their end (or until the deadline or cancel), then the
    // process group ended and the shell reaped.
    void run(RunOutcome& r, Clock::time_point deadline, const std::atomic<bool>* cancel) {
        std::optional<Clock::time_point> exited_at;
        while (true) {
            if (!exited_at && has_exited()) {
                exited_at = Clock::now();
                kill_group();  // leftovers of a finished planner (background jobs)
            }
            const bool open = out_read_.get() >= 0 || err_read_.get() >= 0;
            if (exited_at && (!open || Clock::now() - *exited_at > kExitGrace)) break;
            if (cancel && cancel->load()) {
                r.cancelled = true;
                break;
            }
            const auto now = Clock::now();
            if (now >= deadline) {
                r.timed_out = !exited_at;
                break;
            }
            wait_for_output(r, std::min<Clock::duration>(deadline - now, kTick));
        }
        finish(r);
    }

private:
    [[noreturn]] static void exec_child(char** argv, const char* cwd, int in, int out, int err) {
        ::setpgid(0, 0);
        sigset_t none;
        ::sigemptyset(&none);
        ::sigprocmask(SIG_SETMASK, &none, nullptr);
        ::signal(SIGPIPE, SIG_DFL);  // a server ignores it; the planner should not inherit that
        if (::dup2(in, 0) < 0 || ::dup2(out, 1) < 0 || ::dup2(err, 2) < 0) ::_exit(126);
        if (::chdir(cwd) != 0) ::_exit(126);
        ::close_range(3, ~0U, 0);  // no descriptor of ours leaks into the planner
        ::execve("/bin/sh", argv, environ);
        ::_exit(127);
    }

    // The shell has ended; it stays a zombie (WNOWAIT), so its pid, which is
    // the group's id, cannot be reused before the group is killed.
    bool has_exited() {
        siginfo_t info{};
        return ::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
               info.si_pid == pid_;
    }

    void kill_group() { ::kill(-pid_, SIGKILL); }

    void wait_for_output(RunOutcome& r, Clock::duration wait) {
        std::array<pollfd, 2> fds{};
        int n = 0;
        for (int fd : {out_read_.get(), err_read_.get()})
            if (fd >= 0) fds[n++] = {fd, POLLIN, 0};
        const int ms = static_cast<int>(
            std::max<long long>(1, std::chrono::duration_cast<std::chrono::milliseconds>(wait).count()));
        if (n == 0) {
            ::poll(nullptr, 0, ms);  // only the exit is left to wait for
            return;
        }
        if (::poll(fds.data(), static_cast<nfds_t>(n), ms) <= 0) return;
        for (int i = 0; i < n; ++i)
            if (fds[i].revents != 0) drain(fds[i].fd == out_read_.get() ? out_read_ : err_read_, r);
    }

    // One read from a ready pipe; end of file (or an error) closes it.
    void drain(Fd& fd, RunOutcome& r) {
        char buffer[65536];
        const ssize_t got = ::read(fd.get(), buffer, sizeof buffer);
        if (got < 0 && (errno == EINTR || errno == EAGAIN)) return;
        if (got <= 0) {
            fd.reset();
            return;
        }
        const size_t n = static_cast<size_t>(got);
        if (&fd == &out_read_) {
            if (r.out.size() + n > kMaxStdout)
                r.out_overflow = true;  // drained, not kept
            else
                r.out.append(buffer, n);
            return;
        }
        r.err.append(buffer, n);
        if (r.err.size() > 2 * kStderrKeep) r.err.erase(0, r.err.size() - kStderrKeep);
    }

    void finish(RunOutcome& r) {
        kill_group();
        out_read_.reset();
        err_read_.reset();
        int status = 0;
        while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
        }
        reaped_ = true;
        if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
        if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    }

    pid_t pid_ = -1;
    bool reaped_ = false;
    Fd out_read_, err_read_;
};

RunOutcome run_command(const std::string& command, const std::string& cwd, double time_limit_s,
                       const std::atomic<bool>* cancel) {
    const auto start = Clock::now();
    const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(std::max(time_limit_s, 0.0)));
    RunOutcome r;
    Child child(command, cwd);
    child.run(r, deadline, cancel);
    r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return r;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

bool mentions(const std::string& text, std::initializer_list<const char*> phrases) {
    const std::string l = lower(text);
    return std::any_of(phrases.begin(), phrases.end(),
                       [&](const char* p) { return l.find(p) != std::string::npos; });
}

std::string stderr_tail(const RunOutcome& r) {
    std::string tail = r.err.size() > kStderrTail ? "..." + r.err.substr(r.err.size() - kStderrTail) : r.err;
    while (!tail.empty() && (tail.back() == '\n' || tail.back() == ' ')) tail.pop_back();
    return tail.empty() ? "" : "; stderr: " + tail;
}

std::string how_it_ended(const RunOutcome& r) {
    if (r.signal != 0) return "was killed by signal " + std::to_string(r.signal);
    return "exited with code " + std::to_string(r.exit_code);
}

bool failed(const RunOutcome& r) { return r.signal != 0 || r.exit_code != 0; }

PlanResult with_status(PlanResult r, PlanStatus status, std::string message) {
    r.status = status;
    r.message = std::move(message);
    return r;
}

// A plan the planner printed: solved only if our validator accepts it.
PlanResult judge_plan(PlanResult r, plan::Plan p, const RunOutcome& run, const pddl::Domain& domain,
                      const pddl::Problem& problem) {
    const auto verdict = validation::validate(domain, problem, p);
    if (!verdict.valid) {
        r.stats.rejected_plans = 1;
        return with_status(std::move(r), PlanStatus::InternalError,
                           "the external planner's plan is invalid: " + verdict.reason);
    }
    r.status = PlanStatus::SolvedSatisficing;
    r.plan = std::move(p);
    r.makespan = verdict.makespan;
    r.metric = verdict.metric;
    r.stats.plan_makespans.push_back(verdict.makespan);
    r.stats.plan_seconds.push_back(run.seconds);
    // The plan stands; how the command ended is worth knowing all the same.
    if (run.timed_out)
        r.message = "the time limit ended the planner; the last plan it printed counts";
    else if (run.cancelled)
        r.message = "cancelled; the last plan the planner printed counts";
    else if (failed(run))
        r.message = "the planner command " + how_it_ended(run) + " after printing a plan";
    return r;
}

PlanResult interpret(const RunOutcome& run, const pddl::Domain& domain, const pddl::Problem& problem,
                     double time_limit_s) {
    PlanResult r;
    r.stats.search_seconds = run.seconds;
    if (run.out_overflow)
        return with_status(std::move(r), PlanStatus::InternalError,
                           "the planner printed more than " + std::to_string(kMaxStdout >> 20) +
                               " MiB; its output was not read as a plan");
    std::string parse_error;
    plan::Plan p;
    try {
        p = plan::parse_plan(run.out, "planner output", plan::ParseOptions{true});
    } catch (const pddl::PddlError& e) {
        parse_error = e.what();
    }
    // A plan without steps is still a plan when the planner says it found one
    // (the goal holds already), and not when it says it found none.
    const bool claims_none = mentions(run.out, {"unsolvable", "no solution", "no plan"});
    const bool printed_plan =
        parse_error.empty() &&
        (!p.steps.empty() || (!claims_none && mentions(run.out, {"solution found", "plan found"})));
    if (printed_plan) return judge_plan(std::move(r), std::move(p), run, domain, problem);
    if (run.cancelled) return with_status(std::move(r), PlanStatus::Cancelled, "cancelled");
    if (run.timed_out)
        return with_status(std::move(r), PlanStatus::Timeout,
                           "the planner command did not finish within " + pddl::format_number(time_limit_s) +
                               " s and was killed" + stderr_tail(run));
    if (!parse_error.empty())
        return with_status(std::move(r), PlanStatus::InternalError,
                           "the external planner's output is not a plan: " + parse_error);
    if (claims_none)  // its own search, with its own pruning: not a proof
        return with_status(std::move(r), PlanStatus::UnsolvableIncompletely,
                           "the external planner reports that it found no plan" +
                               (failed(run) ? " (it " + how_it_ended(run) + ")" : std::string()));
    if (failed(run))
        return with_status(std::move(r), PlanStatus::InternalError,
                           "the planner command " + how_it_ended(run) + stderr_tail(run));
    return with_status(std::move(r), PlanStatus::InternalError,
                       "the planner command printed no plan" + stderr_tail(run));
}

PlanResult solve_in(const TempDir& dir, const pddl::Domain& domain, const pddl::Problem& problem,
                    const std::string& domain_text, const std::string& problem_text,
                    const ExternalPlannerOptions& options) {
    const std::string domain_path = dir.file("domain.pddl"), problem_path = dir.file("problem.pddl");
    write_file(domain_path, domain_text);
    write_file(problem_path, problem_text);
    const std::string command =
        expand_command(options.command_template, domain_path, problem_path, options.time_limit_s);
    const RunOutcome run = run_command(command, dir.path(), options.time_limit_s, options.cancel);
    return interpret(run, domain, problem, options.time_limit_s);
}

bool has_placeholder(const std::string& text, const char* name) {
    return text.find(name) != std::string::npos;
}

}  // namespace

std::string shell_quote(const std::string& text) {
    std::string out = "'";
    for (char c : text) {
        if (c == '\'')
            out += "'\\''";
        else
            out += c;
    }
    return out + "'";
}

std::string expand_command(const std::string& command_template, const std::string& domain_path,
                           const std::string& problem_path, double time_limit_s) {
    const std::array<std::pair<std::string, std::string>, 3> values{{
        {"{domain}", shell_quote(domain_path)},
        {"{problem}", shell_quote(problem_path)},
        {"{time}", pddl::format_number(time_limit_s)},
    }};
    std::string out;
    for (size_t i = 0; i < command_template.size();) {
        const auto hit = std::find_if(values.begin(), values.end(), [&](const auto& v) {
            return command_template.compare(i, v.first.size(), v.first) == 0;
        });
        if (hit == values.end()) {
            out += command_template[i++];
            continue;
        }
        out += hit->second;
        i += hit->first.size();
    }
    return out;
}

PlanResult solve_external(const pddl::Domain& domain, const pddl::Problem& problem,
                          const std::string& domain_text, const std::string& problem_text,
                          const ExternalPlannerOptions& options) {
    if (!has_placeholder(options.command_template, "{domain}") ||
        !has_placeholder(options.command_template, "{problem}"))
        return with_status(
            {}, PlanStatus::InternalError,
            "the planner command must name {domain} and {problem}: " + options.command_template);
    try {
        const TempDir dir;
        return solve_in(dir, domain, problem, domain_text, problem_text, options);
    } catch (const std::bad_alloc&) {
        return with_status({}, PlanStatus::MemoryOut, "out of memory");
    } catch (const std::exception& e) {
        return with_status({}, PlanStatus::InternalError,
                           std::string("cannot run the planner command: ") + e.what());
    }
}

PlanResult solve_external(const pddl::Domain& domain, const pddl::Problem& problem,
                          const ExternalPlannerOptions& options) {
    try {
        return solve_external(domain, problem, pddl::to_pddl(domain), pddl::to_pddl(problem), options);
    } catch (const std::exception& e) {
        return with_status({}, PlanStatus::InternalError, std::string("cannot print the model: ") + e.what());
    }
}

}  // namespace plansim::planner
