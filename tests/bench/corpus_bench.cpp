// plansim-bench-corpus: the built-in planner on the classical and numeric
// problems of ../shared/pddl-corpus (issue 15): every pair VAL reads whose
// domain has no durative action, one child process per problem, each plan
// validated again here. Prints one line per problem and the counts and the
// median time of the solved ones; figures for docs/benchmarks.md, never a test.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "planning/pddl/error.hpp"
#include "planning/pddl/parser.hpp"
#include "planning/planner/planner.hpp"
#include "planning/validation/validator.hpp"
#include "tests/bench/child_run.hpp"

namespace fs = std::filesystem;
using namespace plansim;

namespace {

struct Pair {
    std::string name;  // folder/problem
    fs::path domain, problem;
};

bool temporal(const fs::path& domain) {
    std::ifstream in(domain);
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s.find(":durative-action") != std::string::npos;
}

std::vector<Pair> classical_pairs(const fs::path& corpus, const std::vector<std::string>& problems) {
    std::vector<Pair> out;
    std::ifstream in(corpus / "MANIFEST.tsv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
        std::vector<std::string> cols;
        std::istringstream fields(line);
        for (std::string c; std::getline(fields, c, '\t');) cols.push_back(c);
        if (cols.size() < 5 || cols[4] != "parsed") continue;
        if (std::find(problems.begin(), problems.end(), cols[1]) == problems.end()) continue;
        const fs::path domain = corpus / cols[0] / cols[2];
        if (temporal(domain)) continue;
        out.push_back({cols[0] + "/" + cols[1], domain, corpus / cols[0] / (cols[1] + ".pddl")});
    }
    return out;
}

// In the child: plan, validate again, answer "status|valid|seconds|message".
std::string plan_one(const Pair& p, double time_limit, size_t memory_mb) {
    try {
        const pddl::Domain d = pddl::read_domain_file(p.domain.string());
        const pddl::Problem pr = pddl::read_problem_file(p.problem.string(), d);
        planner::PlannerOptions o;
        o.time_limit_s = time_limit;
        o.memory_limit_mb = memory_mb;
        o.anytime = false;  // coverage: the first plan counts
        const planner::PlanResult r = planner::solve(d, pr, o);
        std::string valid = "-";
        if (r.plan) valid = validation::validate(d, pr, *r.plan).valid ? "valid" : "INVALID";
        std::string message = r.message;
        std::replace(message.begin(), message.end(), '\n', ' ');
        return planner::to_string(r.status) + "|" + valid + "|" + message;
    } catch (const std::exception& e) {
        return std::string("error|-|") + e.what();
    }
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"The planner on the classical and numeric problems of ../shared/pddl-corpus"};
    std::string corpus = PLANSIM_SHARED_DIR "/pddl-corpus";
    double time_limit = 10.0;
    size_t memory_mb = 4096;
    std::vector<std::string> problems{"p01", "p02"};
    app.add_option("--corpus", corpus, "The corpus folder (with MANIFEST.tsv)");
    app.add_option("--time-limit", time_limit, "Seconds per problem");
    app.add_option("--memory-limit", memory_mb, "Megabytes per problem");
    app.add_option("--problems", problems, "Which instances of each domain");
    CLI11_PARSE(app, argc, argv);

    const std::vector<Pair> pairs = classical_pairs(corpus, problems);
    if (pairs.empty()) {
        std::cerr << "no classical pairs under " << corpus << "\n";
        return 1;
    }
    std::map<std::string, int> counts;
    std::vector<double> solved_seconds;
    int invalid = 0;
    for (const Pair& p : pairs) {
        const bench::ChildOutcome out = bench::run_in_child(
            [&] { return plan_one(p, time_limit, memory_mb); }, time_limit + 20, memory_mb + 512);
        std::string status = bench::describe_end(out), valid = "-", message;
        if (out.exited && out.exit_code == 0) {
            const size_t a = out.output.find('|'), b = out.output.find('|', a + 1);
            status = out.output.substr(0, a);
            valid = out.output.substr(a + 1, b - a - 1);
            message = out.output.substr(b + 1);
        }
        const bool solved = valid == "valid";
        if (valid == "INVALID") ++invalid;
        ++counts[solved ? "solved" : status];
        if (solved) solved_seconds.push_back(out.wall_seconds);
        std::printf("%s\t%s\t%s\t%.3f\t%s\n", p.name.c_str(), status.c_str(), valid.c_str(), out.wall_seconds,
                    message.substr(0, 160).c_str());
        std::fflush(stdout);
    }
    const int solved = counts["solved"];
    std::printf(
        "\n# %zu classical and numeric pairs at %.0f s: %d solved (%.1f %%), %d invalid plans, median %.3f s "
        "(solved)\n",
        pairs.size(), time_limit, solved, 100.0 * solved / static_cast<double>(pairs.size()), invalid,
        median(solved_seconds));
    for (const auto& [status, n] : counts) std::printf("#   %s: %d\n", status.c_str(), n);
    return 0;
}
