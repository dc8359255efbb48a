#include "server/campaign/slurm_job.hpp"

#include <fstream>
#include <stdexcept>

namespace plansim::campaign {
namespace {

namespace fs = std::filesystem;

// One word for a POSIX shell, in single quotes.
std::string quoted(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

}  // namespace

std::string write_slurm_job(const fs::path& dir, const std::vector<PlannedMission>& missions,
                            const WorldLookup& world_dir, const SlurmOptions& options) {
    if (missions.empty()) throw std::invalid_argument("the campaign has no missions");
    const fs::path root = fs::absolute(dir), slurm = root / "slurm";
    fs::create_directories(slurm / "logs");
    {
        std::ofstream tasks(slurm / "tasks.txt");
        for (const PlannedMission& m : missions)
            tasks << m.id << '\t' << fs::absolute(world_dir(m.spec.at("world").get<std::string>())).string()
                  << '\n';
    }
    {
        std::ofstream script(slurm / "array.sh");
        // plansim-run's 1 (failed) and 4 (partially succeeded) are results, not
        // task failures; 2 (a spec that cannot run) and anything else are.
        script << "#!/bin/bash\n"
               << "# Written by plansim-campaign submit: task i runs mission i of tasks.txt.\n"
               << "#SBATCH --job-name=plansim-campaign\n"
               << "#SBATCH --output=" << (slurm / "logs" / "%A_%a.out").string() << "\n"
               << "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n"
               << "set -u\n"
               << "line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " << quoted((slurm / "tasks.txt").string())
               << ")\n"
               << "id=${line%%$'\\t'*}\nworld=${line#*$'\\t'}\n"
               << "dir=" << quoted((root / "missions").string()) << "/$id\n"
               << quoted(options.plansim_run.string())
               << " \"$dir/spec.json\" --out \"$dir\" --world-dir \"$world\"\n"
               << "rc=$?\n"
               << "if [ $rc -eq 0 ] || [ $rc -eq 1 ] || [ $rc -eq 4 ]; then exit 0; fi\n"
               << "exit $rc\n";
    }
    fs::permissions(slurm / "array.sh", fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
    std::string array = "0-" + std::to_string(missions.size() - 1);
    if (options.array_max) array += "%" + std::to_string(*options.array_max);
    std::string command = "sbatch --parsable --array=" + array;
    if (options.partition) command += " --partition=" + quoted(*options.partition);
    return command + " " + quoted((slurm / "array.sh").string());
}

}  // namespace plansim::campaign
