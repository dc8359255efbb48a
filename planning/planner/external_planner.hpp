// An external planner in place of the built-in one, as ROSPlan's planner
// interface runs POPF: the domain and problem go to files, a command line
// made from a template runs the planner on them, and its standard output is
// read as IPC/POPF plan text, the last plan block counting. The plan is then
// checked by our validator like the built-in planner's: an external planner
// that prints an invalid plan gets it refused, never returned as solved.
#pragma once

#include <atomic>
#include <string>

#include "planning/pddl/ast.hpp"
#include "planning/planner/planner.hpp"

namespace plansim::planner {

struct ExternalPlannerOptions {
    // Run by /bin/sh -c, e.g. "popf {domain} {problem}" or
    // "timeout {time} optic-clp -N {domain} {problem}". {domain} and
    // {problem} (both required) become the shell-quoted paths of the files
    // written for the run; {time} becomes the time limit in seconds.
    std::string command_template;
    // Wall clock. When it runs out, the command's whole process group is
    // killed; a valid plan it printed before then still counts.
    double time_limit_s = 10.0;
    // Set from another thread to stop the run (the process group is killed).
    const std::atomic<bool>* cancel = nullptr;
};

// Runs the planner on `domain_text` and `problem_text`, and validates what it
// prints against `domain` and `problem` (the models parsed from those texts).
// The status is SolvedSatisficing only for a plan the validator accepts; an
// invalid or unreadable plan is an InternalError naming the reason, a run cut
// by the limit without a plan is Timeout, a command that fails is an
// InternalError with its exit status and the tail of its stderr. The files
// live in a private temporary directory (also the command's working
// directory), removed afterwards. Never throws.
PlanResult solve_external(const pddl::Domain& domain, const pddl::Problem& problem,
                          const std::string& domain_text, const std::string& problem_text,
                          const ExternalPlannerOptions& options);

// The same with the texts printed from the models.
PlanResult solve_external(const pddl::Domain& domain, const pddl::Problem& problem,
                          const ExternalPlannerOptions& options);

// The command line for `options.command_template` with the placeholders
// replaced (paths single-quoted for the shell, in one pass so that text a
// placeholder brings in is never itself expanded). Exposed for tests.
std::string expand_command(const std::string& command_template, const std::string& domain_path,
                           const std::string& problem_path, double time_limit_s);

// `text` as one shell word: in single quotes, each ' written as '\''.
std::string shell_quote(const std::string& text);

}  // namespace plansim::planner
