// plansim-run SPEC.json --out DIR [--world-dir D]: one mission, no server. It
// builds the same MissionRun a server's worker builds and writes its record,
// events (JSON lines), plans and artifacts to DIR (mission_folder.hpp): a
// campaign's mission, locally or as a Slurm array task.
// Exit: 0 succeeded, 4 partially_succeeded, 1 failed (or cancelled), 2 a spec
// (or world) that cannot run, or a command line that does not parse.
#include <pthread.h>

#include <csignal>
#include <fstream>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>

#include "server/app/worlds_dir.hpp"
#include "server/campaign/mission_folder.hpp"
#include "server/mission/world.hpp"

namespace {

// A spec file that cannot be read as JSON.
struct UnreadableSpec : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

nlohmann::json read_spec(const std::string& file) {
    std::ifstream in(file);
    if (!in) throw UnreadableSpec("cannot read it");
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
        throw UnreadableSpec(std::string("not JSON: ") + e.what());
    }
}

// SIGINT/SIGTERM (Ctrl-C, scancel) end the mission as cancelled, its record
// written: blocked in every thread and taken by this one.
std::stop_source stop_on_signal() {
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    std::stop_source stop;
    std::thread([signals, stop]() mutable {
        int signal = 0;
        sigwait(&signals, &signal);
        stop.request_stop();
    }).detach();
    return stop;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app(
        "plansim-run: one mission without a server; its record, events, plans and artifacts go to DIR");
    std::string spec_file, out, world_dir;
    app.add_option("spec", spec_file, "the mission spec (JSON, as POST /missions takes it)")->required();
    app.add_option("--out", out, "the folder to write the mission to")->required();
    app.add_option("--world-dir", world_dir, "the world's folder (default: <worlds>/<spec's world>)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    std::stop_source stopping = stop_on_signal();
    namespace mission = plansim::mission;
    try {
        const mission::MissionSpec spec = mission::parse_mission_spec(read_spec(spec_file));
        const std::filesystem::path world = world_dir.empty()
                                                ? plansim::server::default_worlds_dir() / spec.world
                                                : std::filesystem::path(world_dir);
        const nlohmann::json record =
            plansim::campaign::run_into_folder(spec, world, out, stopping.get_token());
        std::cout << record["status"].get<std::string>() << ": " << record["reason"].get<std::string>()
                  << '\n';
        return plansim::campaign::exit_status(
            *mission::parse_mission_status(record["status"].get<std::string>()));
    } catch (const mission::SpecError& e) {
        std::cerr << spec_file << ": " << e.what() << '\n';
        return 2;
    } catch (const UnreadableSpec& e) {
        std::cerr << spec_file << ": " << e.what() << '\n';
        return 2;
    } catch (const mission::WorldError& e) {
        std::cerr << spec_file << ": the world cannot be used: " << e.what() << '\n';
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "plansim-run: " << e.what() << '\n';
        return 1;
    }
}
