// The bench's child runner: a problem that crashes, hangs, blows its memory or
// writes more than a pipe holds must cost that problem only.
#include "tests/bench/child_run.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <new>
#include <string>
#include <vector>

namespace {

using plansim::bench::describe_end;
using plansim::bench::run_in_child;

TEST(ChildRun, ReturnsWhatTheChildWrites) {
    const auto out = run_in_child([] { return std::string("ok\thello\n"); }, 10.0, 0);
    EXPECT_TRUE(out.exited);
    EXPECT_EQ(out.exit_code, 0);
    EXPECT_EQ(out.output, "ok\thello\n");
}

// More than a pipe's buffer: the parent must read while the child writes.
TEST(ChildRun, CarriesOutputLargerThanAPipe) {
    const auto out = run_in_child([] { return std::string(3 << 20, 'x'); }, 10.0, 0);
    EXPECT_TRUE(out.exited);
    EXPECT_EQ(out.output.size(), size_t{3} << 20);
}

TEST(ChildRun, ACrashIsReportedAsOne) {
    const auto out = run_in_child([]() -> std::string { std::abort(); }, 10.0, 0);
    EXPECT_FALSE(out.exited);
    EXPECT_NE(out.signal, 0);
    EXPECT_EQ(describe_end(out).rfind("crashed (", 0), 0u) << describe_end(out);
}

TEST(ChildRun, AHangIsKilledAtTheDeadline) {
    const auto out = run_in_child(
        []() -> std::string {
            for (;;) ::pause();
        },
        0.3, 0);
    EXPECT_TRUE(out.killed);
    EXPECT_EQ(describe_end(out), "killed");
    EXPECT_LT(out.wall_seconds, 5.0);
}

// The address-space cap turns a runaway allocation into bad_alloc in the child.
TEST(ChildRun, TheMemoryCapStopsARunawayChild) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "no address-space cap under AddressSanitizer";
#endif
    const auto out = run_in_child(
        [] {
            std::vector<std::vector<char>> hog;
            for (;;) hog.emplace_back(size_t{64} << 20, 'x');
            return std::string();
        },
        30.0, 256);
    EXPECT_TRUE(out.exited);
    EXPECT_EQ(out.output.rfind("error\t", 0), 0u) << out.output;
}

}  // namespace
