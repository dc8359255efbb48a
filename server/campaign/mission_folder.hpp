// One mission run into a folder, without a server: what plansim-run does, and
// what each mission of a campaign is (locally or as a Slurm array task). The
// folder holds, once the mission has ended:
//   record.json    the outcome (status, reason, sim_duration, replans, goals) and its summary
//                  (goals achieved, re-plan causes, wall time): what a campaign's report reads
//   events.jsonl   every event, one JSON object a line, as GET /missions/{id}/events gives them
//   plans.json     every plan made (MissionRun::plans)
//   artifacts.json the artifacts (kind, path relative to the folder, sim_time); the files under artifacts/
// record.json is written last, through a rename: a folder with one holds a
// finished mission, whatever killed the process that ran it.
#pragma once

#include <filesystem>
#include <stop_token>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/campaign/campaign_report.hpp"
#include "server/mission/events.hpp"
#include "server/mission/mission_run.hpp"
#include "server/mission/mission_spec.hpp"

namespace plansim::campaign {

inline constexpr const char* kRecordFile = "record.json";

// A mission's outcome as a campaign counts it: the outcome's fields, the goals
// achieved of the goals it had, and its re-plans by cause (the causes with
// their numbers written as N, so that "action 3 ... failed" and "action 7 ...
// failed" are one cause). The server's campaigns summarise their missions
// with it too, from the store.
nlohmann::json summarise(const mission::MissionOutcome& outcome,
                         const std::vector<mission::MissionEvent>& events, double wall_s);
// Runs the spec in the world's folder and writes the files above under `out`
// (created); returns the record. Throws mission::SpecError or
// mission::WorldError (the spec does not fit the world) before anything runs.
nlohmann::json run_into_folder(const mission::MissionSpec& spec, const std::filesystem::path& world_dir,
                               const std::filesystem::path& out, std::stop_token stop = {});

// Throws mission::SpecError when a fault of the spec names what the world lacks.
void check_faults_fit(const mission::MissionSpec& spec, const std::filesystem::path& world_dir);

// plansim-run's exit status for a final status: 0 succeeded, 4 partially_succeeded, 1 otherwise.
int exit_status(mission::MissionStatus status);

}  // namespace plansim::campaign
