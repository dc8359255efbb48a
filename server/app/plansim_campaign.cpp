// plansim-campaign: a campaign (server/campaign/campaign_spec.hpp) without a
// server.
//   run CAMPAIGN.json --out DIR [--jobs N] [--worlds W]   expand, run the missions here, report
//   submit CAMPAIGN.json --slurm --out SHARED_DIR [--partition P] [--array-max N]
//                                                         one sbatch --array job of plansim-run tasks
//   report DIR                                            DIR/report.json + report.html; the JSON on stdout
// run resumes a DIR it was stopped in (missions with a record are kept).
// Exit: 0 done, 2 a campaign spec that does not fit (the field named) or a
// command line that does not parse, 1 anything else.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>

#include "server/app/worlds_dir.hpp"
#include "server/campaign/campaign_folder.hpp"
#include "server/campaign/slurm_job.hpp"

namespace {

namespace campaign = plansim::campaign;
namespace fs = std::filesystem;
using nlohmann::json;

json read_json(const std::string& file) {
    std::ifstream in(file);
    if (!in) throw std::invalid_argument(file + ": cannot read it");
    try {
        return json::parse(in);
    } catch (const json::parse_error& e) {
        throw std::invalid_argument(file + ": not JSON: " + e.what());
    }
}

std::string duration_text(double s) {
    char buf[32];
    if (s >= 3600)
        std::snprintf(buf, sizeof buf, "%dh%02dm", int(s / 3600), int(std::fmod(s, 3600) / 60));
    else
        std::snprintf(buf, sizeof buf, "%dm%02ds", int(s / 60), int(std::fmod(s, 60)));
    return buf;
}

// One line, redrawn in place: done/total, a bar, the ETA, success so far per variant.
void draw_progress(const campaign::Progress& p, std::size_t started_done) {
    const std::size_t width = 30, filled = p.total ? width * p.done / p.total : width;
    const std::size_t ran = p.done - started_done;
    std::string line = "\r[" + std::string(filled, '#') + std::string(width - filled, '.') + "] " +
                       std::to_string(p.done) + "/" + std::to_string(p.total);
    if (ran > 0 && p.done < p.total) line += "  ETA " + duration_text(p.elapsed_s / ran * (p.total - p.done));
    for (std::size_t i = 0; i < p.finished.size(); ++i)
        line += "  " + p.finished[i].first + " " + std::to_string(p.succeeded[i].second) + "/" +
                std::to_string(p.finished[i].second) + " ok";
    std::cerr << line << "\033[K" << std::flush;
}

int run(const std::string& spec_file, const fs::path& out, std::size_t jobs, const fs::path& worlds) {
    const campaign::CampaignSpec spec = campaign::parse_campaign_spec(read_json(spec_file));
    const campaign::WorldLookup lookup = [&](const std::string& world) { return worlds / world; };
    const std::vector<campaign::PlannedMission> missions = campaign::expand(spec, lookup);
    if (fs::exists(out / "campaign.json")) {
        if (campaign::to_json(campaign::read_campaign(out).spec) != campaign::to_json(spec))
            throw std::runtime_error(out.string() + " holds another campaign: give a new --out");
    } else {
        campaign::write_campaign(out, spec, missions);
    }
    const bool tty = isatty(STDERR_FILENO);
    std::size_t started_done = SIZE_MAX;
    const auto t0 = std::chrono::steady_clock::now();
    campaign::run_local(out, lookup, jobs, [&](const campaign::Progress& p) {
        if (started_done == SIZE_MAX) started_done = p.done - 1;
        if (tty) draw_progress(p, started_done);
    });
    if (tty) std::cerr << '\n';
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const json report = campaign::write_report(out, wall);
    for (const json& v : report["variants"])
        std::cout << v["name"].get<std::string>() << ": " << v["succeeded"]["count"] << " succeeded, "
                  << v["partially_succeeded"]["count"] << " partially, " << v["failed"]["count"]
                  << " failed of " << v["missions"] << '\n';
    std::cout << "report: " << (out / "report.html").string() << " (" << duration_text(wall) << ")\n";
    return 0;
}

// Expands the campaign into `out` and hands it to sbatch; prints the job id.
int submit(const std::string& spec_file, const fs::path& out, const fs::path& worlds,
           campaign::SlurmOptions options) {
    const campaign::CampaignSpec spec = campaign::parse_campaign_spec(read_json(spec_file));
    const campaign::WorldLookup lookup = [&](const std::string& world) { return worlds / world; };
    const std::vector<campaign::PlannedMission> missions = campaign::expand(spec, lookup);
    if (fs::exists(out / "campaign.json"))
        throw std::runtime_error(out.string() + " holds a campaign already: give a new --out");
    campaign::write_campaign(out, spec, missions);
    if (options.plansim_run.empty())  // beside this binary, where the build and `make install` put both
        options.plansim_run = fs::canonical("/proc/self/exe").parent_path() / "plansim-run";
    const std::string command = campaign::write_slurm_job(out, missions, lookup, options);
    FILE* sbatch = popen((command + " 2>&1").c_str(), "r");
    if (!sbatch) throw std::runtime_error("cannot run sbatch");
    std::string said;
    char buf[256];
    while (fgets(buf, sizeof buf, sbatch)) said += buf;
    const int rc = pclose(sbatch);
    if (rc != 0) throw std::runtime_error(command + " failed: " + said);
    const std::string job = said.substr(0, said.find_first_of(";\n"));
    std::ofstream(out / "slurm" / "job_id") << job << '\n';
    std::cout << job << '\n';
    std::cerr << missions.size() << " missions submitted as Slurm job " << job
              << "; when it is done: plansim-campaign report " << out.string() << '\n';
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app(
        "plansim-campaign: Monte-Carlo campaigns of missions, run here or on Slurm, and their report");
    app.require_subcommand(1);
    std::string spec_file, out, dir, worlds = plansim::server::default_worlds_dir().string();
    std::size_t jobs = std::max(1u, std::thread::hardware_concurrency());
    CLI::App* run_cmd = app.add_subcommand("run", "expand the campaign into DIR and run its missions here");
    run_cmd->add_option("campaign", spec_file, "the campaign spec (JSON)")->required();
    run_cmd->add_option("--out", out, "the campaign's folder")->required();
    run_cmd->add_option("--jobs", jobs, "missions run at once (default: the cores)")
        ->check(CLI::Range(1, 1024));
    run_cmd->add_option("--worlds", worlds, "the folder of worlds (<name>/world.json)");
    CLI::App* submit_cmd =
        app.add_subcommand("submit", "expand the campaign into SHARED_DIR and submit it to Slurm");
    bool slurm = false;
    std::string partition, plansim_run;
    std::size_t array_max = 0;
    submit_cmd->add_option("campaign", spec_file, "the campaign spec (JSON)")->required();
    submit_cmd->add_flag("--slurm", slurm, "submit to Slurm (sbatch --array); the one backend for now")
        ->required();
    submit_cmd->add_option("--out", out, "the campaign's folder, on a file system every node sees")
        ->required();
    submit_cmd->add_option("--partition", partition, "the Slurm partition");
    submit_cmd->add_option("--array-max", array_max, "at most this many tasks at once (--array=...%N)")
        ->check(CLI::Range(1, 1000000));
    submit_cmd->add_option("--worlds", worlds, "the folder of worlds, as the nodes see it");
    submit_cmd->add_option("--plansim-run", plansim_run,
                           "plansim-run as the nodes see it (default: beside this binary)");
    CLI::App* report_cmd =
        app.add_subcommand("report", "write DIR/report.json and report.html; print the JSON");
    report_cmd->add_option("dir", dir, "a campaign's folder")->required();
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    try {
        if (*run_cmd) return run(spec_file, out, jobs, worlds);
        if (*submit_cmd) {
            campaign::SlurmOptions options{plansim_run.empty() ? fs::path() : fs::absolute(plansim_run),
                                           partition.empty() ? std::nullopt : std::optional(partition),
                                           array_max ? std::optional(array_max) : std::nullopt};
            return submit(spec_file, out, fs::absolute(worlds), options);
        }
        std::cout << campaign::write_report(dir).dump(2) << '\n';
        return 0;
    } catch (const plansim::mission::SpecError& e) {
        std::cerr << spec_file << ": " << e.what() << '\n';
        return 2;
    } catch (const std::invalid_argument& e) {
        std::cerr << e.what() << '\n';
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "plansim-campaign: " << e.what() << '\n';
        return 1;
    }
}
