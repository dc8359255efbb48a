// The simple temporal network behind a partial plan: every step is a time
// point, node 0 the plan's start at time 0, and each constraint says
// t[to] >= t[from] + weight (an upper bound is a constraint the other way
// round with a negative weight). Earliest times are longest paths from node 0.
#pragma once

#include <optional>
#include <vector>

namespace plansim::temporal {

struct TemporalConstraint {
    int from = 0;
    int to = 0;
    double weight = 0.0;
};

// The earliest time of each of `nodes` time points (node 0 fixed at 0, every
// other at 0 or later), or nullopt when the constraints contradict each other.
std::optional<std::vector<double>> earliest_times(int nodes,
                                                  const std::vector<TemporalConstraint>& constraints);

}  // namespace plansim::temporal
