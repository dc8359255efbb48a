// Malformed PDDL: each error names the exact line and column and says what was
// expected; nothing, not even 10 MB of noise or mangled benchmark files, gets
// anything out of the parser but a PddlError.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include "planning/pddl/error.hpp"
#include "planning/pddl/parser.hpp"
#include "planning/pddl/printer.hpp"

namespace plansim::pddl {
namespace {

namespace fs = std::filesystem;

// Line 1..: the domain the problem cases are checked against.
const char* kDomain =
    "(define (domain turtlebot) (:requirements :typing :fluents :durative-actions)\n"
    "  (:types waypoint robot)\n"
    "  (:predicates (robot_at ?v - robot ?wp - waypoint) (visited ?wp - waypoint))\n"
    "  (:functions (speed ?v - robot))\n"
    "  (:durative-action goto_waypoint :parameters (?v - robot ?from ?to - waypoint)\n"
    "    :duration (= ?duration 10)\n"
    "    :condition (at start (robot_at ?v ?from))\n"
    "    :effect (and (at start (not (robot_at ?v ?from))) (at end (robot_at ?v ?to)))))\n";

struct Expected {
    int line;
    int column;
    std::string fragment;
};

void check(const PddlError& e, const Expected& x) {
    EXPECT_EQ(e.where().file, "bad.pddl") << e.what();
    EXPECT_EQ(e.where().line, x.line) << e.what();
    EXPECT_EQ(e.where().column, x.column) << e.what();
    EXPECT_NE(e.message().find(x.fragment), std::string::npos)
        << "message: " << e.message() << "\nwanted: " << x.fragment;
}

void expect_domain_error(const std::string& text, const Expected& x) {
    try {
        parse_domain(text, "bad.pddl");
        ADD_FAILURE() << "no error for:\n" << text;
    } catch (const PddlError& e) {
        check(e, x);
    }
}

void expect_problem_error(const std::string& text, const Expected& x) {
    const Domain d = parse_domain(kDomain, "domain.pddl");
    try {
        parse_problem(text, "bad.pddl", d);
        ADD_FAILURE() << "no error for:\n" << text;
    } catch (const PddlError& e) {
        check(e, x);
    }
}

// A problem of kDomain whose :init (on line 3) is given.
std::string problem_with_init(const std::string& init) {
    return "(define (problem p) (:domain turtlebot)\n"
           "  (:objects kenny - robot wp0 wp1 - waypoint)\n"
           "  (:init " +
           init +
           ")\n"
           "  (:goal (visited wp1)))\n";
}

// ---- reading ----

TEST(Malformed, EmptyFile) {
    expect_domain_error("", {1, 1, "expected (define (domain NAME) ...) but the file is empty"});
    expect_domain_error("  ; nothing but a comment\n\n", {1, 1, "file is empty"});
    expect_problem_error("", {1, 1, "expected (define (problem NAME) ...) but the file is empty"});
}

TEST(Malformed, ParenthesisNeverClosed) {
    expect_domain_error("(define (domain d)\n  (:predicates (p)\n", {2, 3, "never closed"});
    expect_domain_error("(define (domain d)", {1, 1, "never closed"});
}

TEST(Malformed, ExtraClosingParenthesis) {
    expect_domain_error("(define (domain d)\n  (:predicates (p)))\n)", {3, 1, "unexpected ')'"});
}

TEST(Malformed, GarbageAndStrayBytes) {
    expect_domain_error("hello world", {1, 1, "expected '(' but found 'hello'"});
    expect_domain_error("(define (domain d)\n  (:predicates (p \xff)))", {2, 19, "byte 0xff"});
    expect_domain_error("(define)", {1, 8, "expected (domain NAME) but found ')'"});
    expect_domain_error("(defne (domain d))", {1, 2, "expected (define (domain NAME) ...)"});
    expect_domain_error("(define (domain d)) (define (domain e))",
                        {1, 21, "expected the end of the file after the domain definition"});
    expect_domain_error("(define (domain d) predicates)",
                        {1, 20, "expected a section such as (:predicates ...) but found 'predicates'"});
}

TEST(Malformed, WrongKindOfFile) {
    expect_domain_error("(define (problem p) (:domain d))",
                        {1, 9, "expected (domain NAME) but found '(problem ...)'"});
    expect_problem_error(kDomain, {1, 9, "expected (problem NAME) but found '(domain ...)'"});
}

TEST(Malformed, DeepNestingIsRefusedNotRecursed) {
    expect_domain_error(std::string(100000, '('), {1, 513, "nesting deeper than 512"});
    // Deep but legal: every walk over it stays within the stack.
    std::string deep;
    for (int i = 0; i < 400; ++i) deep += "(not ";
    deep += "(p)" + std::string(400, ')');
    const Domain d = parse_domain(
        "(define (domain d) (:predicates (p)) (:action a :precondition " + deep + " :effect (p)))",
        "deep.pddl");
    EXPECT_EQ(parse_domain(to_pddl(d), "again"), d);
}

TEST(Malformed, NestingJustBelowTheLimitParsesAndPrints) {
    // 505 levels of conditions and of arithmetic inside define and action: under 512.
    std::string and_chain, sum;
    for (int i = 0; i < 505; ++i) and_chain += "(and ";
    and_chain += "(p)" + std::string(505, ')');
    for (int i = 0; i < 500; ++i) sum += "(+ 1 ";
    sum += "(f)" + std::string(500, ')');
    const Domain d =
        parse_domain("(define (domain d) (:predicates (p)) (:functions (f)) (:action a :precondition " +
                         and_chain + " :effect (increase (f) " + sum + ")))",
                     "deep.pddl");
    EXPECT_EQ(parse_domain(to_pddl(d), "again"), d);
}

TEST(Malformed, MessagesShowHugeNamesShortened) {
    const std::string name(1 << 20, 'q');
    try {
        parse_domain("(define (domain d) (:predicates (p)) (:action a :effect (" + name + ")))", "bad.pddl");
        FAIL() << "no error";
    } catch (const PddlError& e) {
        EXPECT_LT(e.message().size(), 200u);
        EXPECT_NE(e.message().find("undeclared predicate 'qqqq"), std::string::npos);
    }
}

TEST(Malformed, HugeSumsAreBounded) {
    const auto domain_with_sum = [](int terms) {
        std::string sum = "(+";
        for (int i = 0; i < terms; ++i) sum += " 1";
        return "(define (domain d) (:functions (f))\n(:action a :effect (increase (f) " + sum + "))))";
    };
    const Domain ok = parse_domain(domain_with_sum(3000), "sum.pddl");
    EXPECT_EQ(parse_domain(to_pddl(ok), "again"), ok);
    expect_domain_error(domain_with_sum(5000), {2, 8229, "nested deeper than 4096"});
}

// ---- declarations ----

TEST(Malformed, UnknownRequirementAndSection) {
    expect_domain_error("(define (domain d)\n  (:requirements :strips :teleportation))",
                        {2, 26, "unknown requirement ':teleportation'"});
    expect_domain_error("(define (domain d)\n  (:predicates (p))\n  (:axioms (p)))",
                        {3, 4, "unknown section ':axioms'; expected :requirements, :types"});
    expect_domain_error("(define (domain d) (:requirements :time))",
                        {1, 35, "':time' (PDDL+ processes and events) is not supported"});
    expect_domain_error("(define (domain d)\n  (:predicates (p))\n  (:predicates (q)))",
                        {3, 4, "duplicate section ':predicates' (first at line 2, column 3)"});
}

TEST(Malformed, UnsupportedFeaturesAreNamed) {
    expect_domain_error("(define (domain d) (:predicates (p))\n  (:process heat :parameters ()))",
                        {2, 4, "PDDL+ processes (:process) are not supported"});
    expect_domain_error(
        "(define (domain d) (:functions (f))\n"
        "  (:durative-action a :duration (= ?duration 1)\n"
        "    :effect (at end (increase (f) (* #t 2)))))",
        {3, 38, "continuous effects (#t) are not supported"});
}

// The BNF's names start with a letter and hold letters, digits, '-' and '_':
// VAL reads no others, and markup in a name must not reach a viewer.
TEST(Malformed, NamesFollowTheBnf) {
    expect_domain_error("(define (domain 42) (:predicates (p)))",
                        {1, 17, "expected a domain name but found '42'"});
    expect_domain_error("(define (domain d) (:predicates (p ?1)))",
                        {1, 36, "expected a variable such as ?x"});
    expect_domain_error("(define (domain d) (:types _t))", {1, 28, "a name starts with a letter"});
    expect_problem_error(
        "(define (problem p) (:domain turtlebot)\n  (:objects <script>x</script> - robot) (:goal ()))",
        {2, 13, "expected an object name but found '<script>x</script>'"});
}

TEST(Malformed, NumberIsNotATypeName) {
    // VAL refuses it (IPC 2004 promela): number is the type of fluents.
    expect_domain_error("(define (domain d)\n  (:types process number))",
                        {2, 19, "'number' is the type of numeric fluents and cannot name a type"});
}

TEST(Malformed, DerivedPredicates) {
    expect_domain_error("(define (domain d) (:predicates (p))\n  (:derived (q) (p)))",
                        {2, 14, "derived predicate 'q' is not declared in :predicates"});
    expect_domain_error("(define (domain d) (:predicates (p ?x) (q))\n  (:derived (p) (q)))",
                        {2, 13, "derived predicate 'p' takes 1 arguments, its rule has 0"});
    expect_domain_error(
        "(define (domain d) (:predicates (p) (q))\n  (:derived (p) (q))\n  (:action a :effect (p)))",
        {3, 22, "derived predicate 'p' cannot be changed by an effect"});
}

TEST(Malformed, PreferencesAndConstraints) {
    expect_domain_error(
        "(define (domain d) (:predicates (p) (q))\n  (:action a :effect (when (preference (p)) (q))))",
        {2, 28, "preferences are allowed in goals, preconditions and constraints"});
    expect_domain_error("(define (domain d) (:predicates (p))\n  (:constraints (p)))",
                        {2, 17, "expected a constraint such as (always ...)"});
    expect_domain_error("(define (domain d) (:predicates (p))\n  (:constraints (within (p) (p))))",
                        {2, 25, "expected a time but found '(p ...)'"});
    expect_domain_error("(define (domain d) (:predicates (p))\n  (:constraints (at start (p))))",
                        {2, 17, "(at end ...) is the only time one takes"});
    expect_problem_error(
        "(define (problem p) (:domain turtlebot)\n  (:objects wp1 - waypoint)\n"
        "  (:goal (preference v (visited wp1))) (:metric minimize (is-violated w)))",
        {3, 71, "no preference named 'w'"});
}

TEST(Malformed, UndeclaredType) {
    expect_domain_error("(define (domain d) (:types robot)\n  (:predicates (at ?r - robto)))",
                        {2, 25, "undeclared type 'robto'"});
    expect_domain_error("(define (domain d) (:types robot)\n  (:constants c - (either robot rbot)))",
                        {2, 33, "undeclared type 'rbot'"});
    expect_problem_error("(define (problem p) (:domain turtlebot)\n  (:objects kenny - robott) (:goal ()))",
                         {2, 21, "undeclared type 'robott'"});
}

TEST(Malformed, TypeCycle) {
    expect_domain_error("(define (domain d)\n  (:types a - b b - c c - a))",
                        {2, 11, "type cycle: a -> b -> c -> a"});
    expect_domain_error("(define (domain d)\n  (:types x a - a))", {2, 13, "type cycle: a -> a"});
}

TEST(Malformed, DuplicateDeclarations) {
    expect_domain_error("(define (domain d) (:types a b\n  a))",
                        {2, 3, "type 'a' declared twice (first at line 1, column 28)"});
    expect_domain_error("(define (domain d) (:predicates (p)\n  (p ?x)))",
                        {2, 4, "predicate 'p' declared twice"});
    expect_domain_error("(define (domain d) (:functions (f)\n  (f)))", {2, 4, "function 'f' declared twice"});
    expect_domain_error(
        "(define (domain d) (:predicates (p ?x ?y)) (:action a :parameters (?x ?x) :effect (p ?x "
        "?x)))",
        {1, 71, "variable ?x declared twice in this list"});
    expect_domain_error(
        "(define (domain d) (:predicates (p)) (:action a :effect (p))\n  (:action a :effect (p)))",
        {2, 12, "action 'a' declared twice"});
}

TEST(Malformed, UndeclaredPredicateFunctionVariableConstant) {
    expect_domain_error("(define (domain d) (:predicates (p))\n  (:action a :precondition (q) :effect (p)))",
                        {2, 29, "undeclared predicate 'q'"});
    expect_domain_error("(define (domain d) (:functions (f))\n  (:action a :effect (increase (g) 1)))",
                        {2, 33, "undeclared function 'g'"});
    expect_domain_error("(define (domain d) (:predicates (p ?x))\n  (:action a :effect (p ?x)))",
                        {2, 25, "undeclared variable ?x"});
    expect_domain_error("(define (domain d) (:predicates (p ?x))\n  (:action a :effect (p home)))",
                        {2, 25, "undeclared constant 'home'"});
    // A quantifier's variable is gone after its body.
    expect_domain_error(
        "(define (domain d) (:predicates (p ?x))\n"
        "  (:action a :precondition (and (exists (?y) (p ?y)) (p ?y)) :effect ()))",
        {2, 57, "undeclared variable ?y"});
}

TEST(Malformed, WrongArity) {
    expect_domain_error(
        "(define (domain d) (:predicates (at ?a ?b))\n"
        "  (:action a :parameters (?x ?y ?z) :effect (at ?x ?y ?z)))",
        {2, 45, "predicate 'at' takes 2 arguments, got 3"});
    expect_domain_error(
        "(define (domain d) (:functions (f ?a))\n"
        "  (:action a :parameters (?x) :effect (increase (f) 1)))",
        {2, 49, "function 'f' takes 1 argument, got 0"});
    expect_problem_error(problem_with_init("(visited)"),
                         {3, 10, "predicate 'visited' takes 1 argument, got 0"});
}

TEST(Malformed, WrongTypes) {
    expect_problem_error(
        problem_with_init("(robot_at kenny kenny)"),
        {3, 26, "object 'kenny' of type robot cannot fill parameter ?wp - waypoint of 'robot_at'"});
    expect_domain_error(
        "(define (domain d) (:types robot place)\n"
        "  (:predicates (at ?r - robot ?p - place))\n"
        "  (:action a :parameters (?p - place) :effect (at ?p ?p)))",
        {3, 51, "variable ?p - place cannot fill parameter ?r - robot of 'at'"});
    expect_domain_error(
        "(define (domain d) (:types robot place) (:constants home - place)\n"
        "  (:predicates (at ?r - robot ?p - place))\n"
        "  (:action a :parameters (?r - robot) :effect (at home ?r)))",
        {3, 51, "constant 'home' of type place cannot fill parameter ?r - robot of 'at'"});
}

TEST(Malformed, UnknownObject) {
    expect_problem_error(problem_with_init("(robot_at kenny wp9)"), {3, 26, "unknown object 'wp9'"});
    expect_problem_error(problem_with_init("(robot_at ?x wp1)"),
                         {3, 20, "expected an object but found the variable ?x"});
    expect_problem_error(
        "(define (problem p) (:domain turtlebot) (:objects wp1 - waypoint)\n"
        "  (:goal (visited wp2)))",
        {2, 19, "unknown object 'wp2'"});
}

TEST(Malformed, BadNumbers) {
    expect_problem_error(problem_with_init("(= (speed kenny) 1.2.3)"), {3, 27, "malformed number '1.2.3'"});
    expect_problem_error(problem_with_init("(= (speed kenny) fast)"),
                         {3, 27, "expected a number but found 'fast'"});
    expect_problem_error(problem_with_init("(at 1e999 (visited wp0))"), {3, 14, "malformed number '1e999'"});
    expect_problem_error(problem_with_init("(at -1 (visited wp0))"), {3, 14, "a time >= 0"});
    expect_domain_error("(define (domain d) (:functions (f))\n  (:action a :effect (increase (f) 2..5)))",
                        {2, 36, "malformed number '2..5'"});
}

TEST(Malformed, UnsupportedDeclarations) {
    expect_domain_error("(define (domain d)\n  (:functions (f) - int))",
                        {2, 21, "expected 'number' as the type of a function but found 'int'"});
    expect_domain_error("(define (domain d)\n  (:types a object - a))",
                        {2, 13, "type 'object' is the root of the hierarchy"});
    expect_problem_error(problem_with_init("(at 10 (= (speed kenny) 1))"),
                         {3, 17, "timed fluent values such as (at 10 (= (f) 1)) are not supported"});
}

TEST(Malformed, ProblemNamesAnotherDomain) {
    expect_problem_error("(define (problem p)\n  (:domain turtlebott) (:goal ()))",
                         {2, 12, "problem is for domain 'turtlebott' but the domain given is 'turtlebot'"});
    expect_problem_error("(define (problem p) (:goal ()))", {1, 9, "expected (:domain NAME)"});
}

TEST(Malformed, ProblemStructure) {
    expect_problem_error("(define (problem p) (:domain turtlebot) (:init))", {1, 48, "expected (:goal ...)"});
    expect_problem_error(problem_with_init("(not (visited wp0))"), {3, 10, "negative facts are not allowed"});
    expect_problem_error(
        "(define (problem p) (:domain turtlebot)\n  (:goal ()) (:metric cheapest (total-time)))",
        {2, 23, "expected 'minimize' or 'maximize' but found 'cheapest'"});
    expect_problem_error("(define (problem p) (:domain turtlebot extra) (:goal ()))",
                         {1, 40, "expected ')' to close (:domain NAME) but found 'extra'"});
}

TEST(Malformed, DurativeStructure) {
    const std::string head =
        "(define (domain d) (:requirements :durative-actions) (:predicates (p) (q))\n"
        "  (:durative-action a :duration (= ?duration 1)\n";
    expect_domain_error(head + "    :condition (and (p)) :effect (at end (q))))",
                        {3, 21, "expected (at start ...), (over all ...) or (at end ...)"});
    expect_domain_error(head + "    :condition () :effect (q)))",
                        {3, 27, "expected (at start ...) or (at end ...) around each effect"});
    expect_domain_error(head + "    :condition () :effect (over all (q))))",
                        {3, 27, "'over all' is only for conditions"});
    expect_domain_error(head + "    :condition (at start (at end (p))) :effect ()))",
                        {3, 26, "time specifiers cannot be nested"});
    expect_domain_error(
        "(define (domain d) (:predicates (p))\n  (:action a :precondition (at start (p)) :effect ()))",
        {2, 28, "'at start' is only allowed in the condition of a durative action"});
    expect_domain_error(
        "(define (domain d) (:predicates (p))\n  (:durative-action a :duration (< ?duration 1)))",
        {2, 33, "expected (= ?duration ...), (<= ?duration ...) or (>= ?duration ...)"});
    expect_domain_error("(define (domain d) (:predicates (p))\n  (:durative-action a :duration (= ?dur 1)))",
                        {2, 36, "expected ?duration but found '?dur'"});
    expect_domain_error(
        "(define (domain d) (:predicates (p))\n  (:action a :effect (p) :duration (= ?duration 1)))",
        {2, 26, "unknown field ':duration'; expected ':parameters', ':precondition' or ':effect'"});
    expect_domain_error(
        "(define (domain d) (:functions (f))\n  (:action a :effect (increase (f) ?duration)))",
        {2, 36, "?duration is only available"});
    expect_domain_error("(define (domain d) (:predicates (p))\n  (:action a :precondition :effect (p)))",
                        {2, 28, "expected a value after ':precondition' but found ':effect'"});
}

// ---- noise ----

// Only a PddlError may come out; anything else fails the test with its text.
template <class Parse>
void only_pddl_errors(Parse parse, const std::string& what) {
    try {
        parse();
    } catch (const PddlError&) {
    } catch (const std::exception& e) {
        ADD_FAILURE() << what << ": " << typeid(e).name() << ": " << e.what();
    } catch (...) {
        ADD_FAILURE() << what << ": a non-standard exception";
    }
}

TEST(Fuzz, TenMegabytesOfRandomBytes) {
    std::mt19937 rng(20240601);
    std::string noise(10 * 1024 * 1024, '\0');
    for (char& c : noise) c = static_cast<char>(rng() & 0xff);
    const Domain d = parse_domain(kDomain, "domain.pddl");
    only_pddl_errors([&] { parse_domain(noise, "noise"); }, "random bytes as a domain");
    only_pddl_errors([&] { parse_problem(noise, "noise", d); }, "random bytes as a problem");
    // The same from PDDL's own alphabet, so that the reader goes further in.
    const std::string alphabet = "(((()))) ?-:abdefinorst0123456789.\n;\t";
    for (char& c : noise) c = alphabet[rng() % alphabet.size()];
    only_pddl_errors([&] { parse_domain(noise, "noise"); }, "random PDDL characters as a domain");
    // And as the tail of a valid prefix.
    only_pddl_errors(
        [&] { parse_domain("(define (domain d) (:predicates " + noise.substr(0, 1 << 20), "noise"); },
        "a valid prefix with noise");
}

std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Deletes, duplicates and inserts parentheses, tokens and spans of text.
std::string mutate(std::string text, std::mt19937& rng, const std::vector<std::string>& tokens) {
    const int edits = 1 + static_cast<int>(rng() % 5);
    for (int i = 0; i < edits && !text.empty(); ++i) {
        const size_t at = rng() % text.size();
        switch (rng() % 6) {
            case 0: text.erase(at, 1 + rng() % 20); break;
            case 1: text.insert(at, 1, '('); break;
            case 2: text.insert(at, 1, ')'); break;
            case 3: text.insert(at, " " + tokens[rng() % tokens.size()] + " "); break;
            case 4: {  // delete the token at `at`
                size_t end = text.find_first_of(" \t\n()", at);
                text.erase(at, (end == std::string::npos ? text.size() : end) - at);
                break;
            }
            default: text.insert(at, text.substr(rng() % text.size(), rng() % 40)); break;
        }
    }
    return text;
}

std::vector<std::string> tokens_of(const std::string& text) {
    std::vector<std::string> out{"-",  "?x",    "1.2.3", "either", "and",  "not",
                                 "at", "start", "(",     ")",      ":init"};
    std::istringstream in(text);
    for (std::string t; in >> t && out.size() < 400;) out.push_back(t);
    return out;
}

struct Pair {
    std::string domain, problem;
};

std::vector<Pair> benchmark_pairs() {
    std::vector<Pair> pairs;
    const fs::path root = fs::path(PLANSIM_SHARED_DIR) / "benchmarks";
    std::error_code ec;
    if (!fs::is_directory(root, ec)) return pairs;
    std::vector<fs::path> dirs;
    for (const auto& e : fs::directory_iterator(root, ec))
        if (e.is_directory() && fs::exists(e.path() / "p01.pddl")) dirs.push_back(e.path());
    std::sort(dirs.begin(), dirs.end());
    for (const fs::path& dir : dirs) {
        const fs::path domain =
            fs::exists(dir / "domain-p01.pddl") ? dir / "domain-p01.pddl" : dir / "domain.pddl";
        pairs.push_back({read(domain), read(dir / "p01.pddl")});
    }
    return pairs;
}

TEST(Fuzz, MutatedBenchmarksGiveOnlyPddlErrors) {
    std::vector<Pair> pairs = benchmark_pairs();
    if (pairs.empty()) GTEST_SKIP() << "no benchmarks under " << PLANSIM_SHARED_DIR;
    std::mt19937 rng(7);
    int accepted = 0;
    for (int round = 0; round < 600; ++round) {
        const Pair& pair = pairs[rng() % pairs.size()];
        const bool problem_side = rng() % 2 == 1;
        const std::string& original = problem_side ? pair.problem : pair.domain;
        const std::string text = mutate(original, rng, tokens_of(original));
        const std::string what = "round " + std::to_string(round);
        only_pddl_errors(
            [&] {
                const Domain d = parse_domain(problem_side ? pair.domain : text, "d");
                const Problem p = parse_problem(problem_side ? text : pair.problem, "p", d);
                // What still parses must still round-trip.
                const Domain d2 = parse_domain(to_pddl(d), "d2");
                EXPECT_EQ(d2, d) << what;
                EXPECT_EQ(parse_problem(to_pddl(p), "p2", d2), p) << what;
                ++accepted;
            },
            what);
    }
    RecordProperty("accepted", accepted);
}

}  // namespace
}  // namespace plansim::pddl
