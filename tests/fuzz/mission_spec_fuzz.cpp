// Fuzz target: the mission-spec parser, on any JSON document. A spec that
// does not fit must end in SpecError naming the field.
#include <cstddef>
#include <cstdint>

#include <nlohmann/json.hpp>

#include "server/mission/mission_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const nlohmann::json body = nlohmann::json::parse(data, data + size, nullptr, false);
    if (body.is_discarded()) return 0;
    try {
        plansim::mission::parse_mission_spec(body);
    } catch (const plansim::mission::SpecError&) {
    }
    return 0;
}
