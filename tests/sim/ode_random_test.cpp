// sim/physics/ode_random.cpp replaces ODE's process-wide generator with one
// per thread. Its numbers must be libode's, to the bit, and libode's quick
// step must draw from it, not from its own (which it would, silently, if the
// executable stopped exporting the definitions).
#include <dlfcn.h>

#include <gtest/gtest.h>

#include <cstdint>

#include "sim/physics/physics_world.hpp"
#include "sim_test_support.hpp"

namespace plansim::sim {
namespace {

// libode's own definitions: the next ones after this executable's.
template <typename F>
F libode(const char* name) {
    auto* f = reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
    EXPECT_NE(f, nullptr) << name << " is not in libode";
    return f;
}

TEST(OdeRandom, DrawsWhatLibodeDraws) {
    const auto set_seed = libode<void (*)(unsigned long)>("dRandSetSeed");
    const auto rand = libode<unsigned long (*)()>("dRand");
    const auto rand_int = libode<int (*)(int)>("dRandInt");
    const auto rand_real = libode<dReal (*)()>("dRandReal");
    ASSERT_TRUE(set_seed && rand && rand_int && rand_real);
    for (const std::uint32_t seed : {0u, 1u, 42u, 0xdeadbeefu, 0xffffffffu}) {
        set_seed(seed);
        dRandSetSeed(seed);
        for (int i = 0; i < 1000; ++i) ASSERT_EQ(dRand(), rand()) << "seed " << seed;
        // libode's dRandInt and dRandReal draw through dRand, which is now
        // ours: each is compared from the same state, and must leave the same.
        const auto same_from_here = [&](auto ours, auto theirs) {
            const unsigned long before = dRandGetSeed();
            const auto a = ours();
            const unsigned long after = dRandGetSeed();
            dRandSetSeed(before);
            EXPECT_EQ(a, theirs());
            EXPECT_EQ(dRandGetSeed(), after);
        };
        // Every branch of dRandInt's folding, and its edge sizes.
        for (const int n :
             {1, 2, 3, 4, 5, 15, 16, 17, 255, 256, 257, 65535, 65536, 65537, 1 << 24, 0x7fffffff})
            for (int i = 0; i < 200; ++i)
                same_from_here([n] { return dRandInt(n); }, [&] { return rand_int(n); });
        for (int i = 0; i < 200; ++i) same_from_here([] { return dRandReal(); }, rand_real);
    }
}

TEST(OdeRandom, TheQuickStepDrawsFromThisThread) {
    const auto libode_seed = libode<unsigned long (*)()>("dRandGetSeed");
    ASSERT_TRUE(libode_seed);
    const unsigned long untouched = libode_seed();
    PhysicsWorld world(testing::campus()->geometry(), RobotSpec{}, {0, 0, 0}, 7);
    world.set_wheel_speeds(3, 3);
    for (int i = 0; i < 20; ++i) world.step(0.005);
    // The step leaves this thread's generator where the world's stands: it
    // moved from the world's seed, and libode's stayed where it was.
    EXPECT_NE(dRandGetSeed(), 7u);
    EXPECT_EQ(libode_seed(), untouched);
}

}  // namespace
}  // namespace plansim::sim
