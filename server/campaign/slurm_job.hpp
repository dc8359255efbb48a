// A campaign folder as one Slurm job array: task i runs plansim-run on the
// i-th mission of DIR/slurm/tasks.txt into DIR/missions/<id>/, so the
// results land in the layout every backend shares (campaign_folder.hpp) and
// `plansim-campaign report DIR` reads them like a local run's. DIR must be on
// a file system every node sees, and plansim-run and the worlds at the same
// paths there.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "server/campaign/campaign_spec.hpp"

namespace plansim::campaign {

struct SlurmOptions {
    std::filesystem::path plansim_run;  // absolute, as the nodes see it
    std::optional<std::string> partition;
    std::optional<std::size_t> array_max;  // tasks running at once (sbatch --array=0-N%M)
};

// Writes DIR/slurm/tasks.txt (id, world folder a line) and DIR/slurm/array.sh;
// returns the sbatch command line that submits it (its output: the job id).
std::string write_slurm_job(const std::filesystem::path& dir, const std::vector<PlannedMission>& missions,
                            const WorldLookup& world_dir, const SlurmOptions& options);

}  // namespace plansim::campaign
