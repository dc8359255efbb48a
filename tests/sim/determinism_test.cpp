// Same seed, same run: the final pose bit-identical between two runs in one
// process and between two processes (the CLI run twice).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <memory>
#include <thread>

#include "sim_test_support.hpp"

namespace plansim::sim {
namespace {

Pose2 drive(std::uint32_t seed, double noise) {
    SimulationOptions options;
    options.seed = seed;
    options.pose_sensor.sigma_xy = noise;
    options.pose_sensor.sigma_yaw = noise / 10;
    Simulation sim(testing::campus(), options);
    for (const char* goal : {"wp1", "wp4"}) {
        sim.navigate_to(goal);
        EXPECT_EQ(sim.run_navigation(400).state, NavigationState::reached) << goal;
    }
    return sim.true_pose();
}

bool identical(Pose2 a, Pose2 b) { return std::memcmp(&a, &b, sizeof(Pose2)) == 0; }

TEST(SimDeterminism, SameSeedSameFinalPoseBitForBit) {
    EXPECT_TRUE(identical(drive(7, 0.0), drive(7, 0.0)));
    EXPECT_TRUE(identical(drive(7, 0.02), drive(7, 0.02)));
}

TEST(SimDeterminism, ParallelMissionsDoNotDisturbEachOther) {
    const Pose2 alone = drive(11, 0.02);
    Pose2 first{}, second{};
    std::thread a([&] { first = drive(11, 0.02); });
    std::thread b([&] { second = drive(12, 0.02); });
    a.join();
    b.join();
    EXPECT_TRUE(identical(first, alone));
    EXPECT_FALSE(identical(second, alone));
}

TEST(SimDeterminism, AnotherSeedAnotherRun) { EXPECT_FALSE(identical(drive(7, 0.02), drive(8, 0.02))); }

std::string run(const std::string& command) {
    std::array<char, 4096> buffer{};
    std::string out;
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
    if (!pipe) return "popen failed";
    while (std::fgets(buffer.data(), int(buffer.size()), pipe.get())) out += buffer.data();
    return out;
}

// The per-leg lines without their wall-clock figures.
std::string poses(const std::string& output) {
    std::string out;
    std::size_t at = 0;
    while ((at = output.find("pose ", at)) != std::string::npos) {
        const std::size_t end = output.find("  ", at);
        out += output.substr(at, end - at) + "\n";
        at = end;
    }
    return out;
}

TEST(SimDeterminism, TwoProcessesDriveBitIdentically) {
    const std::string command = std::string(PLANSIM_BINARY_DIR) + "/sim/plansim-sim drive --world " +
                                testing::campus_file().string() + " --seed 3 --pose-noise 0.02 wp2 wp5";
    const std::string first = poses(run(command)), second = poses(run(command));
    ASSERT_EQ(std::count(first.begin(), first.end(), '\n'), 2) << first;
    EXPECT_EQ(first, second);
}

}  // namespace
}  // namespace plansim::sim
