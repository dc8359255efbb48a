// The plan text format of POPF and the IPC, read and written:
//
//     ; Plan found with metric 30.002
//     0.000: (goto_waypoint kenny wp0 wp1)  [10.000]
//     10.001: (notify_waypoint kenny wp1)  [20.000]
//
// One step a line: a start time, a colon, the ground action in parentheses
// and, for a durative action, its duration in brackets (instantaneous actions
// have none). ';' starts a comment, up to the end of the line; blank lines are
// allowed. Names are folded to lower case, as everywhere in planning/.
//
// Planner output may hold several plans, each better than the one before
// (POPF's anytime search); the last one counts, as ROSPlan reads POPF. A new
// plan block starts at a step that follows, after the previous step,
//   - a comment announcing a solution ("; Plan found ...", ";;;; Solution Found"), or
//   - with `planner_output`: any line that is not a step (a blank line, the
//     planner's progress output), or
//   - without it: a blank or comment line, when the step's time is earlier
//     than the previous step's.
// Steps within one block need not be sorted by time (the IPC format does not
// ask it), so a plan file whose times go back with nothing in between stays one
// plan, and its validation decides whether it is any good.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "planning/pddl/ast.hpp"

namespace plansim::plan {

struct PlanStep {
    double time = 0.0;
    pddl::Atom action;               // ground: the operator's name and its object arguments
    std::optional<double> duration;  // none for an instantaneous action
    pddl::SourceLocation where;      // the step's first character

    bool operator==(const PlanStep&) const = default;
};

struct Plan {
    std::vector<PlanStep> steps;

    bool operator==(const Plan&) const = default;
};

struct ParseOptions {
    // The text is a planner's whole standard output (POPF's), not a plan file:
    // lines that are neither steps nor comments (progress lines such as
    // "b (3.000 | 20.002)", "Resorting to best-first search") are skipped
    // instead of rejected, and a ';' in the middle of such a line starts a
    // comment as usual (POPF prints "b (1.000 | 20.005);;;; Solution Found").
    bool planner_output = false;
};

// Reads the last plan block of `text`; `file` names it in error locations.
// Throws pddl::PddlError (file, line, column, what was expected) on a malformed
// step, or on any other non-comment line unless options.planner_output is set.
// Text without a step gives an empty plan.
Plan parse_plan(std::string_view text, const std::string& file, const ParseOptions& options = {});

// Reads the file at `path`; a file that cannot be read is a PddlError at line 0.
Plan read_plan_file(const std::string& path, const ParseOptions& options = {});

// One line a step, "%.3f: (name args)  [%.3f]" (no bracket without a duration),
// in the order of `plan.steps`; times and durations rounded to 3 decimals, as POPF prints them.
std::string to_text(const Plan& plan);

// "(name a1 ... an)", as a step prints it.
std::string to_text(const pddl::Atom& action);

// The time the last step ends (its start plus its duration, if it has one); 0 for an empty plan.
double end_time(const Plan& plan);

}  // namespace plansim::plan
