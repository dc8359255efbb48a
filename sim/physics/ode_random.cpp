// ODE's random generator, one per thread.
//
// ODE's quick step reorders its constraint rows with draws from dRand, whose
// state is one process-wide variable. Worlds stepping in parallel threads
// would each see the other's draws, so a run would depend on the timing of
// the other missions. Holding a lock across every step kept runs exact but
// serialised the physics of parallel missions (a third of a campus mission's
// CPU time). These definitions replace ODE's own: libode calls dRand and
// dRandInt through its procedure linkage table, so the executable's
// definitions take precedence over the library's. They are ODE 0.16's
// algorithms to the bit, with the state in thread-local storage, so a world
// draws exactly what it drew under the lock (tests/sim/ode_random_test.cpp
// checks both: the same numbers as libode's, and that libode uses these).
#include <cstdint>

#include <ode/misc.h>

namespace {

thread_local std::uint32_t seed = 0;

}  // namespace

extern "C" {

unsigned long dRand() {
    seed = seed * 1664525u + 1013904223u;
    return seed;
}

unsigned long dRandGetSeed() { return seed; }

void dRandSetSeed(unsigned long s) { seed = static_cast<std::uint32_t>(s); }

// ODE's integer in [0, n): the draw's high bits folded into its low ones,
// more the smaller n is, then scaled to n by a multiplication and a shift.
int dRandInt(int n) {
    std::uint32_t r = static_cast<std::uint32_t>(dRand());
    const auto un = static_cast<std::uint32_t>(n);
    if (un <= 0x10u) {
        r ^= r >> 16;
        r ^= r >> 8;
        r ^= r >> 4;
        if (un <= 0x2u) {
            r ^= r >> 2;
            r ^= r >> 1;
            return static_cast<int>(r & (un >> 1));
        }
        if (un <= 0x4u) {
            r ^= r >> 2;
            return static_cast<int>(((r & 0x3u) * un) >> 2);
        }
        return static_cast<int>(((r & 0xFu) * un) >> 4);
    }
    if (un <= 0x100u) {
        r ^= r >> 16;
        r ^= r >> 8;
        return static_cast<int>(((r & 0xFFu) * un) >> 8);
    }
    if (un <= 0x10000u) {
        r ^= r >> 16;
        return static_cast<int>(((r & 0xFFFFu) * un) >> 16);
    }
    return static_cast<int>((std::uint64_t{r} * un) >> 32);
}

dReal dRandReal() { return static_cast<dReal>(static_cast<double>(dRand()) / double(0xFFFFFFFFu)); }

}  // extern "C"
