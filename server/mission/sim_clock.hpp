// The one clock of a mission (docs/architecture.md, "Time"). It moves only when the loop
// moves it, to the next moment something happens, so a mission runs as fast as
// the CPU allows and two runs with one seed see the same times. Nothing in a
// mission sleeps on the wall clock.
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace plansim::mission {

class SimClock {
public:
    double now() const { return now_.load(std::memory_order_acquire); }

    // Time never goes back; a request to do so is a bug in the caller.
    void advance_to(double t) {
        if (t < now())
            throw std::logic_error("sim clock asked to go back from " + std::to_string(now()) + " to " +
                                   std::to_string(t));
        now_.store(t, std::memory_order_release);
    }

private:
    std::atomic<double> now_{0.0};  // read by HTTP threads (snapshots, status)
};

}  // namespace plansim::mission
