#include "server/mission/symbolic_controller.hpp"

#include <stdexcept>

#include "sim/random/seed.hpp"

namespace plansim::mission {
namespace {

// SplitMix64: a portable generator, so that one seed draws the same numbers
// with every standard library (std::uniform_real_distribution does not).
class SplitMix {
public:
    explicit SplitMix(std::uint64_t seed) : state_(seed) {}
    double uniform() {  // [0, 1)
        std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        z ^= z >> 31;
        return static_cast<double>(z >> 11) * 0x1.0p-53;
    }

private:
    std::uint64_t state_;
};

class SymbolicExecution : public ActionExecution {
public:
    SymbolicExecution(double end, bool fails) : end_(end), fails_(fails) {}
    double next_wake() const override { return end_; }
    Progress step(double now) override {
        if (now < end_) return Progress::running();
        return fails_ ? Progress::failed("the symbolic controller drew a failure") : Progress::succeeded();
    }
    void cancel(double) override {}

private:
    double end_;
    bool fails_;
};

double fraction(const nlohmann::json& options, const std::string& key, const std::string& field) {
    if (!options.contains(key)) return 0;
    const nlohmann::json& v = options[key];
    if (!v.is_number() || v.get<double>() < 0 || v.get<double>() > 1)
        throw std::invalid_argument(field + "." + key + ": must be a number from 0 to 1");
    return v.get<double>();
}

}  // namespace

SymbolicOptions parse_symbolic_options(const nlohmann::json& options, const std::string& field) {
    for (const auto& [key, value] : options.items())
        if (key != "duration_spread" && key != "failure_probability")
            throw std::invalid_argument(field + "." + key + ": unknown option of the symbolic controller");
    return {fraction(options, "duration_spread", field), fraction(options, "failure_probability", field)};
}

std::unique_ptr<ActionExecution> SymbolicController::execute(const ActionRequest& request) {
    // One stream per dispatch: what one action draws does not shift the others.
    SplitMix random(sim::derive_seed(sim::derive_seed(seed_, sim::SeedStream::symbolic_action), request.id));
    const double stretch = 1 + options_.duration_spread * (2 * random.uniform() - 1);
    const bool fails = random.uniform() < options_.failure_probability;
    return std::make_unique<SymbolicExecution>(request.start_time + request.planned_duration * stretch,
                                               fails);
}

}  // namespace plansim::mission
