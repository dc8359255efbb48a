// plansim: the command-line face of planning/ (docs/architecture.md, "Command line").
// Scripts outside the project call it, so subcommands, output lines and exit
// codes are a contract:
//
//   plansim check FILE...                   0 all parse; 1 an error (FILE:LINE:COL: message on stderr)
//   plansim print FILE [--domain D]         0 normalised PDDL on stdout; 1 as check
//   plansim validate DOMAIN PROBLEM PLAN    first stdout line "valid makespan=X" or "invalid: REASON";
//                                           0 valid, 1 invalid, 2 unusable input
//   plansim generate DOMAIN PROBLEM UPDATE...  the problem after the knowledge-base updates;
//                                           0 done, 1 an update rejected, 2 unusable domain or problem
//   plansim plan DOMAIN PROBLEM [--time-limit S] [--seed N]
//                                           the plan in IPC/POPF text, statistics as ';' lines;
//                                           0 solved, 1 unsolvable, 3 time-out, 2 unusable input
//
// A command line that does not parse exits 2 with the reason and a pointer to --help.
//
// Each subcommand is a struct with `add` (declare it and its options) and
// `run` (do it, return the exit code); main() lists them in `commands` and
// runs the one given.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "planning/knowledge/knowledge_base.hpp"
#include "planning/knowledge/problem_generator.hpp"
#include "planning/pddl/error.hpp"
#include "planning/pddl/model.hpp"
#include "planning/pddl/parser.hpp"
#include "planning/pddl/printer.hpp"
#include "planning/pddl/sexpr.hpp"
#include "planning/plan/plan.hpp"
#include "planning/planner/planner.hpp"
#include "planning/validation/validator.hpp"

namespace fs = std::filesystem;
using namespace plansim;

namespace {

// --- Reading PDDL files ------------------------------------------------------

std::optional<std::string> read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) return std::nullopt;
    return text.str();
}

// What a PDDL file defines, read from its first (define ...) without parsing it whole.
struct Header {
    enum class Kind { Unknown, Domain, Problem } kind = Kind::Unknown;
    std::string name;                   // the domain's or the problem's
    std::string domain_name;            // a problem's (:domain NAME), "" when absent
    pddl::SourceLocation domain_where;  // where (:domain NAME) is, else the define
};

// Throws PddlError when the text is not even s-expressions. A file that does
// not start with (define (domain|problem ...)) gives Unknown, and the parser
// says what is wrong with it.
Header peek(const std::string& path) {
    const auto text = read_text(path);
    if (!text) throw pddl::PddlError({path, 0, 0}, "cannot read the file");
    Header h;
    for (const auto& top : pddl::read_sexprs(*text, path)) {
        if (!top.is_list || top.items.size() < 2 || !top.items[0].is_symbol("define")) continue;
        const auto& what = top.items[1];
        if (!what.is_list || what.items.size() < 2 || !what.items[1].is_symbol()) break;
        h.name = what.items[1].atom;
        h.domain_where = top.where;
        if (what.items[0].is_symbol("domain")) {
            h.kind = Header::Kind::Domain;
        } else if (what.items[0].is_symbol("problem")) {
            h.kind = Header::Kind::Problem;
            for (const auto& item : top.items)
                if (item.is_list && item.items.size() >= 2 && item.items[0].is_symbol(":domain") &&
                    item.items[1].is_symbol()) {
                    h.domain_name = item.items[1].atom;
                    h.domain_where = item.where;
                }
        }
        break;
    }
    return h;
}

// The domain name a file declares, or "" when it is no readable domain.
std::string declared_domain(const fs::path& file) {
    try {
        const Header h = peek(file.string());
        return h.kind == Header::Kind::Domain ? h.name : "";
    } catch (const std::exception&) {
        return "";
    }
}

// The domain file that goes with a problem nobody named one for, looked for
// in the problem's folder: domain-<stem>.pddl (the IPC's one domain per
// problem), <stem> with "problem" turned into "domain" (problem_distance.pddl
// -> domain_distance.pddl), domain.pddl, then any other domain*.pddl. The
// first of them that declares the problem's domain wins, else the first found.
std::optional<std::string> domain_beside(const std::string& problem, const std::string& domain_name) {
    const fs::path path(problem);
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    const std::string stem = path.stem().string();
    std::vector<fs::path> candidates{dir / ("domain-" + stem + ".pddl")};
    if (auto at = stem.find("problem"); at != std::string::npos) {
        std::string swapped = stem;
        swapped.replace(at, 7, "domain");
        candidates.push_back(dir / (swapped + ".pddl"));
    }
    candidates.push_back(dir / "domain.pddl");
    std::vector<fs::path> others;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("domain", 0) == 0 && entry.path().extension() == ".pddl")
            others.push_back(entry.path());
    }
    std::sort(others.begin(), others.end());
    candidates.insert(candidates.end(), others.begin(), others.end());

    std::optional<std::string> first;
    for (const auto& c : candidates) {
        if (!fs::is_regular_file(c, ec) || fs::equivalent(c, path, ec)) continue;
        if (!first) first = c.string();
        if (!domain_name.empty() && declared_domain(c) == domain_name) return c.string();
    }
    return first;
}

// Parsed domains by file, each read once; a failure is kept as its message.
class Domains {
public:
    // Returns the domain, or nullptr after printing its error (once) to stderr.
    const pddl::Domain* get(const std::string& path) {
        auto it = cache_.find(path);
        if (it == cache_.end()) {
            Entry e;
            try {
                e.domain = pddl::read_domain_file(path);
            } catch (const pddl::PddlError& err) {
                e.error = err.what();
            } catch (const std::exception& err) {
                e.error = path + ":0:0: " + err.what();
            }
            it = cache_.emplace(path, std::move(e)).first;
        }
        if (it->second.domain) return &*it->second.domain;
        if (!it->second.reported) {
            std::cerr << it->second.error << "\n";
            it->second.reported = true;
        }
        return nullptr;
    }

private:
    struct Entry {
        std::optional<pddl::Domain> domain;
        std::string error;
        bool reported = false;
    };
    std::map<std::string, Entry> cache_;
};

// The domain for a problem: the one given, else the one beside it. Prints why
// there is none and returns nullptr.
const pddl::Domain* domain_for(Domains& domains, const std::string& problem, const Header& h,
                               const std::vector<std::string>& given) {
    std::optional<std::string> file;
    for (const auto& g : given)
        if (declared_domain(g) == h.domain_name) {
            file = g;
            break;
        }
    if (!file && !given.empty()) file = given.front();
    if (!file) file = domain_beside(problem, h.domain_name);
    if (!file) {
        std::cerr << pddl::PddlError(
                         h.domain_where,
                         "a problem needs its domain" +
                             (h.domain_name.empty() ? std::string() : " '" + h.domain_name + "'") +
                             ": name its file on the command line or put domain.pddl beside it")
                         .what()
                  << "\n";
        return nullptr;
    }
    return domains.get(*file);
}

// Runs `f`, printing a PddlError (or anything else) as FILE:LINE:COL: message.
bool reported(const std::string& file, const std::function<void()>& f) {
    try {
        f();
        return true;
    } catch (const pddl::PddlError& e) {
        std::cerr << e.what() << "\n";
    } catch (const std::exception& e) {
        std::cerr << file << ":0:0: " << e.what() << "\n";
    }
    return false;
}

// A domain and its problem, the first error printed; nullopt when either is unusable.
std::optional<pddl::Model> read_model(const std::string& domain_file, const std::string& problem_file) {
    std::optional<pddl::Model> m;
    if (!reported(domain_file, [&] { m = pddl::load_model_files(domain_file, problem_file); }))
        return std::nullopt;
    return m;
}

// --- check ---------------------------------------------------------------------

struct Check {
    std::vector<std::string> files;

    CLI::App* add(CLI::App& app) {
        auto* cmd =
            app.add_subcommand("check", "Parse PDDL domains and problems and report the first error of each");
        cmd->add_option("FILE", files,
                        "Domain and problem files. A problem is read with the domain given among "
                        "FILE... that it names (else the first), or else the one beside it")
            ->required();
        cmd->footer("Exit 0 when every file parses; 1 otherwise, with FILE:LINE:COL: message on stderr.");
        return cmd;
    }

    int run() {
        Domains domains;
        std::vector<std::string> domain_files;
        std::vector<std::optional<Header>> headers;
        for (const auto& f : files) {
            std::optional<Header> h;
            try {
                h = peek(f);
            } catch (const pddl::PddlError&) {  // reported below, where the file is read
            }
            if (h && h->kind == Header::Kind::Domain) domain_files.push_back(f);
            headers.push_back(h);
        }
        bool ok = true;
        for (std::size_t i = 0; i < files.size(); ++i) {
            const std::string& f = files[i];
            const auto& h = headers[i];
            if (h && h->kind == Header::Kind::Problem) {
                const pddl::Domain* domain = domain_for(domains, f, *h, domain_files);
                if (!domain) {
                    ok = false;
                    continue;
                }
                ok &= reported(f, [&] {
                    const pddl::Problem p = pddl::read_problem_file(f, *domain);
                    std::cout << f << ": problem " << p.name << " (domain " << domain->name << ")\n";
                });
            } else {
                // A domain, or a file that is neither: the domain parser says what is wrong.
                if (const pddl::Domain* d = domains.get(f))
                    std::cout << f << ": domain " << d->name << "\n";
                else
                    ok = false;
            }
        }
        return ok ? 0 : 1;
    }
};

// --- print ---------------------------------------------------------------------

struct Print {
    std::string file;
    std::string domain;

    CLI::App* add(CLI::App& app) {
        auto* cmd = app.add_subcommand("print", "Print a PDDL domain or problem in normalised form");
        cmd->add_option("FILE", file, "A domain or a problem")->required();
        cmd->add_option("--domain", domain, "The domain of a problem (default: the one beside it)");
        cmd->footer("Exit 0 with the PDDL on stdout; 1 with FILE:LINE:COL: message on stderr.");
        return cmd;
    }

    int run() {
        Domains domains;
        std::optional<Header> h;
        if (!reported(file, [&] { h = peek(file); })) return 1;
        if (h->kind != Header::Kind::Problem) {
            const pddl::Domain* d = domains.get(file);
            if (!d) return 1;
            std::cout << pddl::to_pddl(*d);
            return 0;
        }
        const pddl::Domain* d =
            domain_for(domains, file, *h,
                       domain.empty() ? std::vector<std::string>{} : std::vector<std::string>{domain});
        if (!d) return 1;
        return reported(file, [&] { std::cout << pddl::to_pddl(pddl::read_problem_file(file, *d)); }) ? 0 : 1;
    }
};

// --- validate ------------------------------------------------------------------

std::string format_time(double t) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f", t == 0.0 ? 0.0 : t);
    return buf;
}

struct Validate {
    std::string domain, problem, plan;
    double tolerance = validation::ValidationOptions{}.tolerance;
    bool planner_output = false;

    CLI::App* add(CLI::App& app) {
        auto* cmd = app.add_subcommand(
            "validate", "Check a timed plan against a domain and problem (PDDL 2.1 semantics, as VAL)");
        cmd->add_option("DOMAIN", domain, "The domain file")->required();
        cmd->add_option("PROBLEM", problem, "The problem file")->required();
        cmd->add_option("PLAN", plan,
                        "The plan: 'TIME: (action args) [DURATION]' lines, as POPF and the IPC write them")
            ->required();
        cmd->add_option("-t,--tolerance", tolerance,
                        "As VAL's -t: happenings closer than this are mutually exclusive")
            ->capture_default_str()
            ->check(CLI::PositiveNumber);
        cmd->add_flag("--planner-output", planner_output,
                      "PLAN is a planner's whole output (POPF's): skip other lines, take the last plan");
        cmd->footer(
            "First line on stdout: 'valid makespan=X' (then 'metric=Y' when the problem has a metric) or "
            "'invalid: REASON'.\nExit 0 valid, 1 invalid, 2 unusable input (FILE:LINE:COL: message on "
            "stderr).");
        return cmd;
    }

    int run() {
        const std::optional<pddl::Model> m = read_model(domain, problem);
        std::optional<plan::Plan> steps;
        if (!m ||
            !reported(plan, [&] { steps = plan::read_plan_file(plan, {.planner_output = planner_output}); }))
            return 2;
        const validation::ValidationResult r =
            validation::validate(m->domain, m->problem, *steps, {.tolerance = tolerance});
        if (r.valid) {
            std::cout << "valid makespan=" << format_time(r.makespan) << "\n";
            if (r.metric) std::cout << "metric=" << format_time(*r.metric) << "\n";
            return 0;
        }
        std::cout << "invalid: " << r.reason << "\n";
        return 1;
    }
};

// --- generate ------------------------------------------------------------------

// The knowledge-base updates of `generate`, one s-expression each:
constexpr const char* kUpdateHelp =
    "UPDATE is one s-expression (or several in one argument), applied in order:\n"
    "  (add-instance NAME TYPE)          (remove-instance NAME)   also removes what mentions it\n"
    "  (add-fact (p a b))                (remove-fact (p a b))\n"
    "  (set-fluent (f a b) NUMBER)       (remove-fluent (f a b))\n"
    "  (add-goal GOAL)                   (remove-goal GOAL)       GOAL: e.g. (notified wp1), (and ...)\n"
    "  (set-metric minimize|maximize EXPR)   (remove-metric)\n"
    "  (add-til TIME LITERAL)            (remove-til TIME LITERAL)  LITERAL: (p a) or (not (p a))\n"
    "  (clear-facts)  (clear-goals)  (clear)\n"
    "Each is checked against the domain as the knowledge base checks updates.";

// Reads updates, resolving names against the knowledge base as it is when
// each is applied (so an instance added by one update can be used by the next).
class UpdateReader {
public:
    UpdateReader(std::string text, std::string file) : text_(std::move(text)), file_(std::move(file)) {
        // Offsets of line starts, to turn an expression's location back into its text.
        lines_.push_back(0);
        for (std::size_t i = 0; i < text_.size(); ++i)
            if (text_[i] == '\n') lines_.push_back(i + 1);
    }

    const std::string& file() const { return file_; }
    std::vector<pddl::SExpr> expressions() const { return pddl::read_sexprs(text_, file_); }

    knowledge::Update read(const pddl::SExpr& e, const knowledge::KnowledgeBase& kb) const {
        using knowledge::Update;
        if (!e.is_list || e.items.empty() || !e.items[0].is_symbol())
            fail(e, "expected an update such as (add-fact (p a)); see 'plansim generate --help'");
        const std::string& op = e.items[0].atom;
        auto want = [&](std::size_t n) {
            if (e.items.size() != n + 1)
                fail(e, "(" + op + " ...) takes " + std::to_string(n) + " argument" + (n == 1 ? "" : "s") +
                            ", found " + std::to_string(e.items.size() - 1));
        };
        if (op == "add-instance") {
            want(2);
            return Update::add_instance(symbol(e.items[1], "an instance name"), symbol(e.items[2], "a type"));
        }
        if (op == "remove-instance") {
            want(1);
            return Update::remove_instance(symbol(e.items[1], "an instance name"));
        }
        if (op == "add-fact" || op == "remove-fact") {
            want(1);
            pddl::Atom fact = fact_of(e.items[1], kb);
            return op == "add-fact" ? Update::add_fact(std::move(fact))
                                    : Update::remove_fact(std::move(fact));
        }
        if (op == "set-fluent") {
            want(2);
            return Update::set_fluent(head(e.items[1]), number(e.items[2], "a number"));
        }
        if (op == "remove-fluent") {
            want(1);
            return Update::remove_fluent(head(e.items[1]));
        }
        if (op == "add-goal" || op == "remove-goal") {
            want(1);
            pddl::Condition goal = pddl::parse_goal(alone(e.items[1]), file_, kb.domain(), kb.problem());
            return op == "add-goal" ? Update::add_goal(std::move(goal))
                                    : Update::remove_goal(std::move(goal));
        }
        if (op == "set-metric") {
            want(2);
            const std::string dir = symbol(e.items[1], "minimize or maximize");
            if (dir != "minimize" && dir != "maximize") fail(e.items[1], "expected minimize or maximize");
            return Update::set_metric({dir == "minimize", expression(e.items[2])});
        }
        if (op == "remove-metric") {
            want(0);
            return Update::remove_metric();
        }
        if (op == "add-til" || op == "remove-til") {
            want(2);
            pddl::TimedLiteral til;
            til.time = number(e.items[1], "a time");
            const pddl::SExpr* lit = &e.items[2];
            if (lit->is_list && lit->items.size() == 2 && lit->items[0].is_symbol("not")) {
                til.positive = false;
                lit = &lit->items[1];
            }
            til.atom = fact_of(*lit, kb);
            return op == "add-til" ? Update::add_timed_literal(std::move(til))
                                   : Update::remove_timed_literal(std::move(til));
        }
        if (op == "clear-facts" || op == "clear-goals" || op == "clear") {
            want(0);
            return op == "clear"         ? Update::clear_all()
                   : op == "clear-goals" ? Update::clear_goals()
                                         : Update::clear_facts();
        }
        fail(e.items[0], "unknown update '" + op + "'; see 'plansim generate --help'");
    }

    std::string text_of(const pddl::SExpr& e) const {
        const std::size_t from = offset(e.where);
        std::size_t to = e.is_list ? offset(e.end) + 1 : from + e.atom.size();
        return text_.substr(from, std::min(to, text_.size()) - from);
    }

private:
    [[noreturn]] void fail(const pddl::SExpr& e, const std::string& message) const {
        throw pddl::PddlError(e.where, message);
    }

    std::size_t offset(const pddl::SourceLocation& w) const {
        const std::size_t line =
            std::clamp<std::size_t>(static_cast<std::size_t>(std::max(w.line, 1)), 1, lines_.size());
        return std::min(lines_[line - 1] + static_cast<std::size_t>(std::max(w.column, 1)) - 1, text_.size());
    }

    // The text with everything but `e` blanked out, so that the parser's
    // locations in it are those of the whole update.
    std::string alone(const pddl::SExpr& e) const {
        std::string out = text_;
        const std::size_t from = offset(e.where);
        const std::size_t to = from + text_of(e).size();
        for (std::size_t i = 0; i < out.size(); ++i)
            if ((i < from || i >= to) && out[i] != '\n') out[i] = ' ';
        return out;
    }

    pddl::Atom fact_of(const pddl::SExpr& e, const knowledge::KnowledgeBase& kb) const {
        return pddl::parse_fact(alone(e), file_, kb.domain(), kb.problem());
    }

    std::string symbol(const pddl::SExpr& e, const std::string& what) const {
        if (!e.is_symbol()) fail(e, "expected " + what);
        return e.atom;
    }

    double number(const pddl::SExpr& e, const std::string& what) const {
        double v = 0;
        if (!e.is_symbol() || !pddl::parse_number(e.atom, v)) fail(e, "expected " + what);
        return v;
    }

    pddl::Atom head(const pddl::SExpr& e) const {
        if (!e.is_list || e.items.empty()) fail(e, "expected a fluent such as (distance wp0 wp1)");
        pddl::Atom a;
        a.name = symbol(e.items[0], "a function name");
        for (std::size_t i = 1; i < e.items.size(); ++i)
            a.args.push_back({symbol(e.items[i], "an object name")});
        return a;
    }

    pddl::NumericExpr expression(const pddl::SExpr& e) const {
        using K = pddl::NumericExpr::Kind;
        if (e.is_symbol()) return pddl::NumericExpr::number(number(e, "a number or a numeric expression"));
        if (e.items.empty()) fail(e, "expected a numeric expression");
        if (e.items[0].is_symbol("total-time") && e.items.size() == 1)
            return pddl::NumericExpr::fluent({"total-time", {}});
        static const std::map<std::string, K> ops{
            {"+", K::Add}, {"-", K::Subtract}, {"*", K::Multiply}, {"/", K::Divide}};
        if (e.items[0].is_symbol()) {
            if (auto op = ops.find(e.items[0].atom); op != ops.end()) {
                pddl::NumericExpr n;
                if (op->second == K::Subtract && e.items.size() == 2) {
                    n.kind = K::Negate;
                } else if (e.items.size() == 3) {
                    n.kind = op->second;
                } else {
                    fail(e, "expected (" + op->first + " a b)");
                }
                for (std::size_t i = 1; i < e.items.size(); ++i) n.children.push_back(expression(e.items[i]));
                return n;
            }
        }
        return pddl::NumericExpr::fluent(head(e));
    }

    std::string text_;
    std::string file_;
    std::vector<std::size_t> lines_;
};

struct Generate {
    std::string domain, problem;
    std::vector<std::string> updates;
    bool all_goals = false;

    CLI::App* add(CLI::App& app) {
        auto* cmd = app.add_subcommand(
            "generate",
            "Load a problem into a knowledge base, apply updates, and print the problem generated from it");
        cmd->add_option("DOMAIN", domain, "The domain file")->required();
        cmd->add_option("PROBLEM", problem, "The problem file")->required();
        cmd->add_option("UPDATE", updates, "Knowledge-base updates, applied in order (see below)");
        cmd->add_flag("--all-goals", all_goals,
                      "Keep the goals that already hold (default: only the open ones, as for a re-plan)");
        cmd->footer(
            std::string(kUpdateHelp) +
            "\nExit 0 with the problem on stdout; 1 when an update is malformed or rejected (nothing is "
            "printed); 2 when the domain or problem is unusable.");
        return cmd;
    }

    int run() {
        const std::optional<pddl::Model> m = read_model(domain, problem);
        if (!m) return 2;
        std::optional<knowledge::KnowledgeBase> kb;
        if (!reported(problem, [&] { kb.emplace(m->domain, m->problem); })) return 2;
        for (std::size_t i = 0; i < updates.size(); ++i) {
            const UpdateReader reader(updates[i], "update " + std::to_string(i + 1));
            try {
                for (const auto& e : reader.expressions()) {
                    try {
                        kb->update(reader.read(e, *kb));
                    } catch (const knowledge::KnowledgeError& err) {
                        std::cerr << pddl::PddlError(e.where, std::string(knowledge::code_name(err.code())) +
                                                                  ": " + err.what() + " in " +
                                                                  reader.text_of(e))
                                         .what()
                                  << "\n";
                        return 1;
                    }
                }
            } catch (const pddl::PddlError& err) {
                std::cerr << err.what() << "\n";
                return 1;
            }
        }
        knowledge::GeneratorOptions options;
        options.open_goals_only = !all_goals;
        std::cout << knowledge::ProblemGenerator(*kb).generate_text(options);
        return 0;
    }
};

// --- plan ----------------------------------------------------------------------

struct Plan {
    std::string domain, problem;
    planner::PlannerOptions options;
    bool first_only = false;

    CLI::App* add(CLI::App& app) {
        auto* cmd = app.add_subcommand(
            "plan", "Find a temporal plan with the built-in planner (every plan is validated)");
        cmd->add_option("DOMAIN", domain, "The domain file")->required();
        cmd->add_option("PROBLEM", problem, "The problem file")->required();
        cmd->add_option("--time-limit", options.time_limit_s, "Wall-clock seconds for grounding and search")
            ->capture_default_str()
            ->check(CLI::PositiveNumber);
        cmd->add_option("--seed", options.seed, "Seed of the search's tie-breaking: same seed, same plan")
            ->capture_default_str();
        cmd->add_option("--memory-limit", options.memory_limit_mb, "Megabytes the search may keep")
            ->capture_default_str();
        cmd->add_flag("--first", first_only, "Stop at the first plan instead of looking for a shorter one");
        cmd->footer(
            "The plan on stdout as POPF prints it ('0.000: (action args)  [duration]'), statistics as ';' "
            "lines before it.\nExit 0 solved, 1 proven or found unsolvable, 3 time-out (or memory "
            "limit), 2 unusable input (also a PDDL feature the planner does not support).");
        return cmd;
    }

    int run() {
        const std::optional<pddl::Model> m = read_model(domain, problem);
        if (!m) return 2;
        options.anytime = !first_only;
        const planner::PlanResult r = planner::solve(m->domain, m->problem, options);
        std::cout << planner::format_result(r);
        switch (r.status) {
            case planner::PlanStatus::SolvedSatisficing:
            case planner::PlanStatus::SolvedOptimally: return 0;
            case planner::PlanStatus::UnsolvableProven:
            case planner::PlanStatus::UnsolvableIncompletely: return 1;
            case planner::PlanStatus::UnsupportedProblem:  // unusable to this planner
                std::cerr << "plansim: " << r.message << "\n";
                return 2;
            case planner::PlanStatus::InternalError: std::cerr << "plansim: " << r.message << "\n"; return 3;
            default: return 3;  // time-out, memory limit, cancelled
        }
    }
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "plansim: plan, read, write, check and validate PDDL 2.1 temporal domains, problems and plans"};
    app.require_subcommand(1);
    app.footer("Run 'plansim SUBCOMMAND --help' for a subcommand's arguments.");

    Check check;
    Print print;
    Validate validate;
    Generate generate;
    Plan plan;
    const std::vector<std::pair<CLI::App*, std::function<int()>>> commands{
        {plan.add(app), [&] { return plan.run(); }},
        {check.add(app), [&] { return check.run(); }},
        {print.add(app), [&] { return print.run(); }},
        {validate.add(app), [&] { return validate.run(); }},
        {generate.add(app), [&] { return generate.run(); }},
    };

    // CLI11 would answer "plansim nosuch --help" with the main help and exit 0;
    // a script probing for a subcommand must learn that it does not exist.
    if (argc > 1 && argv[1][0] != '-') {
        const auto known = app.get_subcommands([&](CLI::App* sub) { return sub->get_name() == argv[1]; });
        if (known.empty()) {
            std::cerr << "plansim: no subcommand '" << argv[1]
                      << "'\nRun with --help for more information.\n";
            return 2;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {  // --help
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    }
    for (const auto& [cmd, run] : commands) {
        if (!cmd->parsed()) continue;
        try {
            return run();
        } catch (const std::exception& e) {
            std::cerr << "plansim: " << e.what() << "\n";
            return 2;
        }
    }
    return 2;
}
