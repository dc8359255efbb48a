// Fuzz target: the plan reader, and the validator on whatever it reads, for
// the exam-reminder domain and problem. A malformed plan must end in
// pddl::PddlError; a readable one gets a verdict, valid or not.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "planning/pddl/error.hpp"
#include "planning/plan/plan.hpp"
#include "planning/validation/validator.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const plansim::pddl::Domain domain = plansim::fuzz::exam_domain();
    static const plansim::pddl::Problem problem = plansim::fuzz::exam_problem(domain);
    try {
        const plansim::plan::Plan plan = plansim::plan::parse_plan(
            std::string_view(reinterpret_cast<const char*>(data), size), "fuzz-plan");
        if (plan.steps.size() <= 64) plansim::validation::validate(domain, problem, plan);
    } catch (const plansim::pddl::PddlError&) {
    }
    return 0;
}
