// Fuzz target: the PDDL reader. The first byte picks what the rest is read
// as: a domain, or a problem of the exam-reminder domain. Malformed input
// must end in pddl::PddlError (with a place), never in a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "planning/pddl/error.hpp"
#include "planning/pddl/parser.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
    try {
        if (data[0] % 2 == 0) {
            plansim::pddl::parse_domain(text, "fuzz-domain");
        } else {
            static const plansim::pddl::Domain domain = plansim::fuzz::exam_domain();
            plansim::pddl::parse_problem(text, "fuzz-problem", domain);
        }
    } catch (const plansim::pddl::PddlError&) {
    }
    return 0;
}
