// plansim-bench-planner: the built-in planner over the shared benchmark set
// and the scaled exam-reminder mission, one child process per problem, each
// plan validated again here, compared with POPF's baseline (issue 3, items 8
// and 9 and its Targets). Writes docs/benchmarks.md up to its first section
// of another bench's figures, and keeps those.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "planning/pddl/error.hpp"
#include "planning/pddl/parser.hpp"
#include "planning/plan/plan.hpp"
#include "planning/planner/planner.hpp"
#include "planning/scenario/exam_reminder.hpp"
#include "planning/validation/validator.hpp"
#include "tests/bench/child_run.hpp"

namespace fs = std::filesystem;
using namespace plansim;

namespace {

// ---- settings and inputs ---------------------------------------------------

struct Settings {
    std::string benchmarks = PLANSIM_SHARED_DIR "/benchmarks";
    std::vector<std::string> domains;  // empty: all
    int first = 5;
    double time_limit = 60.0;
    size_t memory_limit_mb = 8192;  // POPF's baseline ran with 8 GB
    std::vector<int> exam_rooms{5, 10, 20, 50, 100, 200};
    bool exam_distance = false;
    bool no_exam = false;
    bool no_anytime = false;
    uint64_t seed = 1;
    std::string output = PLANSIM_SOURCE_DIR "/docs/benchmarks.md";
    std::string popf;  // default: beside the benchmarks
    std::string command_line;
};

// One problem to run: a benchmark file, or a generated exam-reminder text.
struct Job {
    std::string domain, problem;  // the table's labels
    fs::path domain_file, problem_file;
    std::string problem_text;  // when generated
};

struct Row {
    Job job;
    std::string status;
    double seconds = 0.0;              // wall, the whole child: parse, ground, search
    std::optional<double> first_plan;  // seconds into solve() when the first plan came
    size_t states = 0;                 // evaluated
    std::optional<double> makespan;
    std::optional<bool> valid;  // none: no plan returned
    std::string message;
    bool solved() const { return valid.value_or(false); }
};

struct Popf {
    bool solved = false;
    double seconds = 0.0;
    std::optional<double> makespan;
    bool valid = false;
    bool solved_validly() const { return solved && valid; }
};
using PopfTable = std::map<std::pair<std::string, std::string>, Popf>;

std::string quote(const std::string& arg) {
    if (!arg.empty() && arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_./,=:+-") == std::string::npos)
        return arg;
    std::string out = "'";
    for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

std::string join_command(int argc, char** argv) {
    std::string out;
    for (int i = 0; i < argc; ++i) out += (i ? " " : "") + quote(argv[i]);
    return out;
}

// ---- the benchmark set -------------------------------------------------------

// pNN.pddl files of a domain folder, in numeric order.
std::vector<std::pair<int, fs::path>> problem_files(const fs::path& dir) {
    static const std::regex name(R"(p(\d+)\.pddl)");
    std::vector<std::pair<int, fs::path>> out;
    for (const auto& entry : fs::directory_iterator(dir)) {
        std::smatch m;
        const std::string file = entry.path().filename().string();
        if (std::regex_match(file, m, name)) out.emplace_back(std::stoi(m[1]), entry.path());
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::string> domain_names(const fs::path& root) {
    std::vector<std::string> out;
    for (const auto& entry : fs::directory_iterator(root))
        if (entry.is_directory() && !problem_files(entry.path()).empty())
            out.push_back(entry.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

// As ../shared/benchmarks/README.md says: domain-pNN.pddl, where it exists,
// goes with pNN.pddl instead of domain.pddl.
std::vector<Job> benchmark_jobs(const Settings& s) {
    const fs::path root(s.benchmarks);
    const auto all = domain_names(root);
    for (const auto& d : s.domains)
        if (std::find(all.begin(), all.end(), d) == all.end())
            throw std::runtime_error("no domain '" + d + "' under " + s.benchmarks);
    std::vector<Job> jobs;
    for (const auto& d : s.domains.empty() ? all : s.domains) {
        const auto problems = problem_files(root / d);
        for (size_t i = 0; i < problems.size() && static_cast<int>(i) < s.first; ++i) {
            const fs::path& p = problems[i].second;
            const std::string stem = p.stem().string();
            fs::path domain = root / d / ("domain-" + stem + ".pddl");
            if (!fs::exists(domain)) domain = root / d / "domain.pddl";
            jobs.push_back({d, stem, domain, p, ""});
        }
    }
    return jobs;
}

std::vector<Job> exam_jobs(const Settings& s) {
    const fs::path dir = PLANSIM_SOURCE_DIR "/pddl/exam_reminder";
    std::vector<Job> jobs;
    for (bool distance : {false, true}) {
        if (distance && !s.exam_distance) continue;
        for (int rooms : s.exam_rooms)
            jobs.push_back({distance ? "exam_reminder_distance" : "exam_reminder", std::to_string(rooms),
                            dir / (distance ? "domain_distance.pddl" : "domain.pddl"),
                            "exam_reminder_" + std::to_string(rooms) + ".pddl",
                            scenario::exam_reminder_problem(rooms, distance, s.seed)});
    }
    return jobs;
}

// domain, problem, solved, wall_s, makespan, valid; a header line first.
PopfTable read_popf(const std::string& path) {
    PopfTable table;
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
        std::istringstream fields(line);
        std::string domain, problem, solved, wall, makespan, valid;
        if (!std::getline(fields, domain, '\t') || !std::getline(fields, problem, '\t') ||
            !std::getline(fields, solved, '\t') || !std::getline(fields, wall, '\t') ||
            !std::getline(fields, makespan, '\t') || !std::getline(fields, valid, '\t'))
            continue;
        Popf p{solved == "1", 0.0, std::nullopt, valid == "1"};
        pddl::parse_number(wall, p.seconds);
        double m = 0.0;
        if (pddl::parse_number(makespan, m)) p.makespan = m;
        table[{domain, problem}] = p;
    }
    return table;
}

// ---- one problem, in a child process ---------------------------------------

pddl::Problem load_problem(const Job& job, const pddl::Domain& domain) {
    if (job.problem_text.empty()) return pddl::read_problem_file(job.problem_file.string(), domain);
    return pddl::parse_problem(job.problem_text, job.problem_file.string(), domain);
}

std::string one_line(std::string text) {
    std::replace_if(
        text.begin(), text.end(), [](char c) { return c == '\t' || c == '\n' || c == '\r'; }, ' ');
    return text;
}

// The child's answer: "ok STATUS FIRST STATES MESSAGE" (tab-separated) on the
// first line, the plan text after it. The parent re-validates the text, so
// what is judged is exactly what a user of the plan would read.
std::string solve_job(const Job& job, const Settings& s) {
    try {
        const pddl::Domain domain = pddl::read_domain_file(job.domain_file.string());
        const pddl::Problem problem = load_problem(job, domain);
        planner::PlannerOptions options;
        options.time_limit_s = s.time_limit;
        options.memory_limit_mb = s.memory_limit_mb;
        options.seed = s.seed;
        options.anytime = !s.no_anytime;
        const planner::PlanResult r = planner::solve(domain, problem, options);
        const double first = r.stats.plan_seconds.empty() ? -1.0 : r.stats.plan_seconds.front();
        std::string out = "ok\t" + planner::to_string(r.status) + "\t" + std::to_string(first) + "\t" +
                          std::to_string(r.stats.evaluated) + "\t" + one_line(r.message) + "\n";
        return r.plan ? out + plan::to_text(*r.plan) : out;
    } catch (const pddl::PddlError& e) {
        return std::string("ok\tunusable_input\t-1\t0\t") + one_line(e.what()) + "\n";
    }
}

// The plan judged here, from its text, by our validator.
void validate_in_parent(const Job& job, const std::string& plan_text, Row& row) {
    try {
        const pddl::Domain domain = pddl::read_domain_file(job.domain_file.string());
        const pddl::Problem problem = load_problem(job, domain);
        const plan::Plan plan = plan::parse_plan(plan_text, "plan");
        const auto verdict = validation::validate(domain, problem, plan);
        row.valid = verdict.valid;
        if (verdict.valid)
            row.makespan = verdict.makespan;
        else
            row.message = "invalid: " + verdict.reason;
    } catch (const std::exception& e) {
        row.valid = false;
        row.message = std::string("could not validate: ") + e.what();
    }
}

void read_record(const std::string& output, Row& row) {
    const size_t eol = output.find('\n');
    std::istringstream head(output.substr(0, eol));
    std::string tag, status, first, states;
    std::getline(head, tag, '\t');
    if (tag != "ok") {  // the child's catch-all: "error\tWHAT"
        row.status = "internal_error";
        std::getline(head, row.message);
        return;
    }
    std::getline(head, status, '\t');
    std::getline(head, first, '\t');
    std::getline(head, states, '\t');
    std::getline(head, row.message);
    row.status = status;
    double f = -1.0;
    if (pddl::parse_number(first, f) && f >= 0.0) row.first_plan = f;
    row.states = states.empty() ? 0 : std::stoull(states);
    const std::string plan_text = eol == std::string::npos ? "" : output.substr(eol + 1);
    if (status == planner::to_string(planner::PlanStatus::SolvedSatisficing) ||
        status == planner::to_string(planner::PlanStatus::SolvedOptimally))
        validate_in_parent(row.job, plan_text, row);
}

Row run_job(const Job& job, const Settings& s) {
    Row row;
    row.job = job;
    // The planner stops itself at the time limit; the 10 s more catch a child
    // that does not. The address-space cap is a backstop above the planner's
    // own memory limit, so a blow-up ends in bad_alloc here, not in the OOM killer.
    const bench::ChildOutcome out =
        bench::run_in_child([&] { return solve_job(job, s); }, s.time_limit + 10.0, s.memory_limit_mb + 2048);
    row.seconds = out.wall_seconds;
    if (out.exited && out.exit_code == 0 && !out.output.empty())
        read_record(out.output, row);
    else
        row.status = bench::describe_end(out);
    return row;
}

// ---- tables ------------------------------------------------------------------

std::string fixed(double v, int decimals) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
    return buffer;
}

std::string opt(const std::optional<double>& v, int decimals) { return v ? fixed(*v, decimals) : "-"; }

std::string yes_no(const std::optional<bool>& v) { return !v ? "-" : *v ? "yes" : "NO"; }

const Popf* find_popf(const PopfTable& popf, const Row& r) {
    const auto it = popf.find({r.job.domain, r.job.problem});
    return it == popf.end() ? nullptr : &it->second;
}

void benchmark_header(std::ostream& os) {
    os << "| domain | problem | status | s | first plan s | states | makespan | valid "
          "| POPF | POPF s | POPF makespan | POPF valid |\n"
          "|---|---|---|---:|---:|---:|---:|---|---|---:|---:|---|\n";
}

void benchmark_row(std::ostream& os, const Row& r, const PopfTable& popf) {
    os << "| " << r.job.domain << " | " << r.job.problem << " | " << r.status << " | " << fixed(r.seconds, 2)
       << " | " << opt(r.first_plan, 3) << " | " << r.states << " | " << opt(r.makespan, 3) << " | "
       << yes_no(r.valid) << " | ";
    if (const Popf* p = find_popf(popf, r))
        os << (p->solved ? "solved" : "unsolved") << " | " << fixed(p->seconds, 2) << " | "
           << opt(p->makespan, 3) << " | " << (p->solved ? (p->valid ? "yes" : "NO") : "-") << " |\n";
    else
        os << "- | - | - | - |\n";
}

void exam_header(std::ostream& os) {
    os << "| domain | rooms | status | s | first plan s | states | makespan | valid |\n"
          "|---|---:|---|---:|---:|---:|---:|---|\n";
}

void exam_row(std::ostream& os, const Row& r) {
    os << "| " << r.job.domain << " | " << r.job.problem << " | " << r.status << " | " << fixed(r.seconds, 2)
       << " | " << opt(r.first_plan, 3) << " | " << r.states << " | " << opt(r.makespan, 3) << " | "
       << yes_no(r.valid) << " |\n";
}

// ---- the summary ---------------------------------------------------------------

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2.0;
}

std::string percent(size_t part, size_t whole) {
    return whole ? fixed(100.0 * static_cast<double>(part) / static_cast<double>(whole), 1) + " %" : "-";
}

std::string met(bool ok) { return ok ? "met" : "**not met**"; }

struct Figures {
    size_t total = 0, ours = 0, popf_valid = 0, popf_solved = 0, common = 0, no_worse = 0;
    size_t returned = 0, valid = 0, only_ours = 0;
    std::vector<double> our_times, our_first, popf_times;
    std::vector<std::string> missed;  // POPF solves validly, we do not
};

Figures figures(const std::vector<Row>& rows, const PopfTable& popf) {
    Figures f;
    for (const Row& r : rows) {
        const Popf* p = find_popf(popf, r);
        const bool theirs = p && p->solved_validly();
        ++f.total;
        f.ours += r.solved();
        f.popf_valid += theirs;
        f.popf_solved += p && p->solved;
        f.returned += r.valid.has_value();
        f.valid += r.solved();
        if (theirs && !r.solved())
            f.missed.push_back(r.job.domain + " " + r.job.problem + " (" + r.status + ")");
        if (!theirs && r.solved()) ++f.only_ours;
        if (!theirs || !r.solved()) continue;
        ++f.common;
        f.our_times.push_back(r.seconds);
        f.our_first.push_back(r.first_plan.value_or(r.seconds));
        f.popf_times.push_back(p->seconds);
        f.no_worse += p->makespan && *r.makespan <= *p->makespan + 0.001;
    }
    return f;
}

void write_summary(std::ostream& os, const Figures& f) {
    const double ours = median(f.our_times), first = median(f.our_first), theirs = median(f.popf_times);
    os << "- Coverage: ours " << f.ours << "/" << f.total << " (" << percent(f.ours, f.total) << "), POPF "
       << f.popf_valid << "/" << f.total << " valid (" << percent(f.popf_valid, f.total) << "; "
       << f.popf_solved << " returned a plan); solved by us and not validly by POPF: " << f.only_ours
       << ".\n";
    os << "- POPF solves validly, we do not: " << f.missed.size() << (f.missed.empty() ? "" : ":");
    for (size_t i = 0; i < f.missed.size(); ++i) os << (i ? ", " : " ") << f.missed[i];
    os << "\n- Solved by both: " << f.common << "; median wall time ours " << fixed(ours, 3)
       << " s (first plan " << fixed(first, 3) << " s), POPF " << fixed(theirs, 3) << " s; ratio ours/POPF "
       << (theirs > 0 ? fixed(ours / theirs, 2) : "-")
       << " (first plan: " << (theirs > 0 ? fixed(first / theirs, 2) : "-") << ").\n";
    os << "- Makespan no worse than POPF's (+0.001): " << f.no_worse << "/" << f.common << " ("
       << percent(f.no_worse, f.common) << ").\n";
    os << "- Validity: " << f.valid << "/" << f.returned << " returned plans valid ("
       << percent(f.valid, f.returned) << ").\n";
}

// The targets hold for POPF's own settings; under others they are a hint only.
bool official(const Settings& s) { return s.time_limit == 60.0 && s.first == 5 && s.domains.empty(); }

void write_targets(std::ostream& os, const Figures& f, const Settings& s) {
    const double ours = median(f.our_times), theirs = median(f.popf_times);
    const double whole = f.total ? static_cast<double>(f.ours) / static_cast<double>(f.total) : 0.0;
    const double quality = f.common ? static_cast<double>(f.no_worse) / static_cast<double>(f.common) : 0.0;
    os << "\nTargets of issue 3"
       << (official(s) ? ""
                       : " (set for 60 s and the first 5 problems of every "
                         "domain, as POPF ran; indicative only here)")
       << ":\n\n"
       << "- every problem POPF solves validly: " << met(f.missed.empty()) << "\n"
       << "- at least 90 % of the whole set: " << met(whole >= 0.9) << "\n"
       << "- median time at most half of POPF's: " << met(f.common && ours <= theirs / 2.0) << "\n"
       << "- makespan no worse on at least 80 %: " << met(f.common && quality >= 0.8) << "\n"
       << "- 100 % of returned plans valid: " << met(f.valid == f.returned) << "\n";
}

void write_unsolved(std::ostream& os, const std::vector<Row>& rows) {
    bool any = false;
    for (const Row& r : rows) {
        if (r.solved()) continue;
        if (!any) os << "\nNot solved, and why:\n\n";
        any = true;
        os << "- " << r.job.domain << " " << r.job.problem << ": " << r.status
           << (r.message.empty() ? "" : " — " + r.message.substr(0, 200)) << "\n";
    }
}

void write_exam_targets(std::ostream& os, const std::vector<Row>& rows) {
    os << "\nPOPF, as issue 3 gives it (paper's domain): 0.04 s for 5 rooms, 0.09 s for 20, 0.8 s for 40, "
          "13 s for 80. Targets: 100 rooms under 1 s, 200 rooms under 10 s.\n";
    for (const Row& r : rows) {
        if (r.job.domain != "exam_reminder") continue;
        const double limit = r.job.problem == "100" ? 1.0 : r.job.problem == "200" ? 10.0 : 0.0;
        if (limit > 0)
            os << "- " << r.job.problem << " rooms under " << fixed(limit, 0)
               << " s: " << met(r.solved() && r.seconds < limit) << " (wall " << fixed(r.seconds, 2)
               << " s, first plan " << opt(r.first_plan, 2) << " s)\n";
    }
}

// ---- the machine and the report --------------------------------------------

std::string first_value(const std::string& file, const std::string& key) {
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(key, 0) == 0) {
            const size_t colon = line.find(':');
            const size_t start = line.find_first_not_of(" \t", colon + 1);
            return start == std::string::npos ? "" : line.substr(start);
        }
    return "unknown";
}

std::string machine() {
    const std::string mem = first_value("/proc/meminfo", "MemTotal");  // "24000000 kB"
    double kb = 0.0;
    const std::string gib =
        pddl::parse_number(mem.substr(0, mem.find(' ')), kb) ? fixed(kb / 1048576.0, 1) + " GiB" : mem;
    double load[3] = {0, 0, 0};
    const int n = ::getloadavg(load, 3);
    return std::to_string(::sysconf(_SC_NPROCESSORS_ONLN)) + " cores (nproc), " +
           first_value("/proc/cpuinfo", "model name") + ", " + gib + " memory" +
           (n == 3 ? ", load average " + fixed(load[0], 2) + " " + fixed(load[1], 2) + " " +
                         fixed(load[2], 2) + " at the start"
                   : "");
}

std::string utc_now() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    ::gmtime_r(&t, &tm);
    char buffer[64];
    std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M UTC", &tm);
    return buffer;
}

struct Report {
    std::string machine, started;
    bool have_set = false;
    std::vector<Row> benchmark, exam;
    PopfTable popf;
};

void write_settings(std::ostream& os, const Settings& s, const Report& r) {
    os << "Produced by `plansim-bench-planner` on " << r.started << " with\n\n    " << s.command_line
       << "\n\n"
       << "Machine: " << r.machine << ".\n\n"
       << "Each problem ran in its own child process: " << fixed(s.time_limit, 0)
       << " s time limit (the child is "
       << "killed 10 s after), " << s.memory_limit_mb << " MB memory limit, seed " << s.seed << ", anytime "
       << (s.no_anytime ? "off" : "on") << ". *s* is the child's wall time (parsing, grounding, search and "
       << "improvement), *first plan s* when the first plan came; *valid* is our validator's verdict on the "
       << "plan text, re-read in the parent. POPF's columns are `popf_baseline.tsv` (VAL's verdict).\n";
}

// The report's sections after this bench's own: the other benches' figures,
// written up by hand. A rewrite keeps them as they are.
std::string sections_not_ours(const fs::path& report) {
    static const std::set<std::string> ours = {"## Benchmark set", "## Exam reminder, scaled"};
    std::ifstream in(report);
    std::string kept;
    bool keeping = false;
    for (std::string line; std::getline(in, line);) {
        keeping = keeping || (line.starts_with("## ") && !ours.count(line));
        if (keeping) kept += line + "\n";
    }
    return kept;
}

void write_report(const Settings& s, const Report& r) {
    const fs::path out(s.output);
    if (out.has_parent_path()) fs::create_directories(out.parent_path());
    const std::string kept = sections_not_ours(out);
    std::ofstream os(out);
    os << "# Planner benchmarks\n\n";
    write_settings(os, s, r);
    os << "\n## Benchmark set\n\n";
    if (!r.have_set) {
        os << "The benchmark set is absent (" << s.benchmarks << "): only the exam-reminder rows ran.\n";
    } else {
        os << "The first " << s.first << " problems of each domain under `" << s.benchmarks << "`.\n\n";
        benchmark_header(os);
        for (const Row& row : r.benchmark) benchmark_row(os, row, r.popf);
        os << "\n### Summary\n\n";
        const Figures f = figures(r.benchmark, r.popf);
        write_summary(os, f);
        write_targets(os, f, s);
        write_unsolved(os, r.benchmark);
    }
    os << "\n## Exam reminder, scaled\n\nGenerated by `planning/scenario/exam_reminder` (seed " << s.seed
       << ").\n\n";
    exam_header(os);
    for (const Row& row : r.exam) exam_row(os, row);
    write_exam_targets(os, r.exam);
    if (!kept.empty()) os << "\n" << kept;
}

// ---- main --------------------------------------------------------------------

void add_options(CLI::App& app, Settings& s) {
    app.add_option("--benchmarks", s.benchmarks, "The benchmark collection")->capture_default_str();
    app.add_option("--domains", s.domains, "Domains to run, comma-separated (default: all)")->delimiter(',');
    app.add_option("--first", s.first, "The first N problems of each domain")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    app.add_option("--time-limit", s.time_limit, "Seconds per problem")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    app.add_option("--memory-limit", s.memory_limit_mb, "MB per problem")->capture_default_str();
    app.add_option("--exam-rooms", s.exam_rooms, "Exam-reminder sizes, comma-separated")
        ->delimiter(',')
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    app.add_flag("--exam-distance", s.exam_distance,
                 "Also run the campus (distance) variant of the exam reminder");
    app.add_flag("--no-exam", s.no_exam, "Skip the exam-reminder rows");
    app.add_flag("--no-anytime", s.no_anytime, "Stop at the first plan instead of improving it");
    app.add_option("--seed", s.seed, "Planner and campus seed")->capture_default_str();
    app.add_option("--output", s.output, "The markdown report")->capture_default_str();
    app.add_option("--popf", s.popf, "POPF's results (default: popf_baseline.tsv beside the benchmarks)");
}

std::vector<Row> run_all(const std::vector<Job>& jobs, const Settings& s, const PopfTable* popf) {
    std::vector<Row> rows;
    for (const Job& job : jobs) {
        rows.push_back(run_job(job, s));
        if (popf)
            benchmark_row(std::cout, rows.back(), *popf);
        else
            exam_row(std::cout, rows.back());
        std::cout.flush();
    }
    return rows;
}

int run_bench(Settings& s) {
    Report r{machine(), utc_now(), fs::is_directory(s.benchmarks), {}, {}, {}};
    if (s.popf.empty()) s.popf = (fs::path(s.benchmarks) / "popf_baseline.tsv").string();
    std::cout << "Machine: " << r.machine << "\n\n";
    if (r.have_set) {
        r.popf = read_popf(s.popf);
        const auto jobs = benchmark_jobs(s);
        benchmark_header(std::cout);
        r.benchmark = run_all(jobs, s, &r.popf);
        std::cout << "\n";
        const Figures f = figures(r.benchmark, r.popf);
        write_summary(std::cout, f);
        write_targets(std::cout, f, s);
    } else {
        std::cout << "The benchmark set is absent (" << s.benchmarks
                  << "): only the exam-reminder rows run.\n";
    }
    if (!s.no_exam) {
        std::cout << "\n";
        exam_header(std::cout);
        r.exam = run_all(exam_jobs(s), s, nullptr);
        write_exam_targets(std::cout, r.exam);
    }
    write_report(s, r);
    std::cout << "\nWrote " << s.output << "\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Settings s;
    s.command_line = join_command(argc, argv);
    CLI::App app{"Runs the built-in planner over the benchmark set and the scaled exam reminder"};
    add_options(app, s);
    CLI11_PARSE(app, argc, argv);
    try {
        return run_bench(s);
    } catch (const std::exception& e) {
        std::cerr << "plansim-bench-planner: " << e.what() << "\n";
        return 2;
    }
}
