// Runs a function in a child process and collects what it writes, so that a
// crash, a hang or a memory blow-up in one benchmark problem costs that
// problem only, never the bench.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace plansim::bench {

struct ChildOutcome {
    std::string output;   // what the child wrote, complete only when `exited`
    bool exited = false;  // it returned normally (any exit code)
    int exit_code = 0;
    int signal = 0;             // the signal that ended it, if one did
    bool killed = false;        // we killed it at the deadline
    double wall_seconds = 0.0;  // from fork to its end
};

// Forks; the child sets an address-space limit of `memory_limit_mb` (none
// when 0, nor under AddressSanitizer), calls `work` and writes the string it returns to the parent
// through a pipe, then _exits (nothing of the parent's state is flushed or
// destroyed twice). The parent kills it after `deadline_seconds`.
ChildOutcome run_in_child(const std::function<std::string()>& work, double deadline_seconds,
                          std::size_t memory_limit_mb);

// "killed", "crashed (Segmentation fault)", "exit 3": how a child that gave
// no result ended, for the table.
std::string describe_end(const ChildOutcome& outcome);

}  // namespace plansim::bench
