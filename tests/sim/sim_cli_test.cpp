// plansim-sim's map and distances subcommands, and its errors.
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>

#include "sim_test_support.hpp"

namespace plansim::sim {
namespace {

struct Result {
    int status = -1;
    std::string out;
};

Result run(const std::string& arguments) {
    const std::string command = std::string(PLANSIM_BINARY_DIR) + "/sim/plansim-sim " + arguments + " 2>&1";
    Result r;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return r;
    std::array<char, 4096> buffer{};
    while (std::fgets(buffer.data(), int(buffer.size()), pipe)) r.out += buffer.data();
    const int status = pclose(pipe);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

const std::string world = "--world " + testing::campus_file().string();

TEST(SimCli, MapWritesAPng) {
    const auto file = std::filesystem::temp_directory_path() / "plansim_sim_cli_map.png";
    const Result r = run("map " + world + " --inflated --out " + file.string());
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_GT(std::filesystem::file_size(file), 1000u);
    std::filesystem::remove(file);
}

TEST(SimCli, DistancesTellAClosedRoomApart) {
    const Result open = run("distances " + world);
    ASSERT_EQ(open.status, 0) << open.out;
    EXPECT_NE(open.out.find("wp3"), std::string::npos);
    const Result closed =
        run("distances " + world + " --fault '{\"type\":\"close_door\",\"door\":\"door3\"}'");
    ASSERT_EQ(closed.status, 0) << closed.out;
    const auto row = closed.out.find("\nwp3");
    ASSERT_NE(row, std::string::npos) << closed.out;
    EXPECT_NE(closed.out.substr(row, closed.out.find('\n', row + 1) - row).find(" -"), std::string::npos)
        << closed.out;
}

TEST(SimCli, ErrorsNameTheirCause) {
    const Result missing = run("distances --world /nonexistent/world.json");
    EXPECT_EQ(missing.status, 2);
    EXPECT_NE(missing.out.find("/nonexistent/world.json"), std::string::npos) << missing.out;
    const Result fault = run("drive " + world + " --fault '{\"type\":\"close_door\"}' wp1");
    EXPECT_EQ(fault.status, 2);
    EXPECT_NE(fault.out.find("--fault 1.door: is required"), std::string::npos) << fault.out;
    const Result waypoint = run("drive " + world + " wp9");
    EXPECT_EQ(waypoint.status, 2);
    EXPECT_NE(waypoint.out.find("no waypoint 'wp9'"), std::string::npos) << waypoint.out;
}

}  // namespace
}  // namespace plansim::sim
