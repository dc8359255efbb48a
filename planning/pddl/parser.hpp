// The grammar stage of reading PDDL 2.1: s-expressions (sexpr.hpp) to the typed
// model (ast.hpp), with every semantic check the model's users rely on: types,
// predicates, functions, constants and objects declared before use, arities,
// argument types, variables bound. Each failure is a PddlError pinned to the
// symbol or list at fault, saying what was expected and what was found.
#pragma once

#include <string>
#include <string_view>

#include "planning/pddl/ast.hpp"

namespace plansim::pddl {

// `file` only names the text in locations and in Domain::file/Problem::file.
Domain parse_domain(std::string_view text, const std::string& file);
Problem parse_problem(std::string_view text, const std::string& file, const Domain& domain);

// As above, reading the file first; a file that cannot be read is a PddlError
// at line 0, column 0 of that file.
Domain read_domain_file(const std::string& path);
Problem read_problem_file(const std::string& path, const Domain& domain);

// One goal description, such as "(and (notified wp1) (visited wp2))", checked
// against the domain and the problem's objects (and the domain's constants),
// as the goals of a mission or a knowledge-base update arrive.
Condition parse_goal(std::string_view text, const std::string& file, const Domain& domain,
                     const Problem& problem);

// One ground fact, such as "(robot_at kenny wp0)", checked the same way.
Atom parse_fact(std::string_view text, const std::string& file, const Domain& domain, const Problem& problem);

// Reads `text` as one finite PDDL number ("10", "-2.5", "1e3"), as the parser
// does; other readers (the plan format) share it. False when `text` is anything
// else ("1.2.3", "inf", "", "10s").
bool parse_number(std::string_view text, double& value);

}  // namespace plansim::pddl
