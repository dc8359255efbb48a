#include "server/storage_keeper.hpp"

#include <algorithm>
#include <string>

#include <spdlog/spdlog.h>

#include "server/mission/mission_run.hpp"

namespace plansim::server {

void StorageKeeper::sweep(std::uint64_t running_bytes) {
    expire_missions();
    enforce_total_quota(running_bytes);
}

void StorageKeeper::expire_missions() {
    const std::string before = limits_.retention.count() > 0
                                   ? wall_time_at(std::chrono::system_clock::now() - limits_.retention)
                                   : "";
    for (const std::string& id : store_.expired_missions(limits_.max_missions, before)) {
        store_.remove_mission(id);
        spdlog::info(
            "mission {}: deleted whole under the storage limits (missions kept: {}, finished before: {})", id,
            limits_.max_missions > 0 ? std::to_string(limits_.max_missions) : "no limit",
            before.empty() ? "no limit" : before);
    }
}

void StorageKeeper::enforce_total_quota(std::uint64_t running_bytes) {
    const std::uint64_t quota = limits_.artifact_quota_total_bytes;
    if (quota == 0) return;
    std::uint64_t used = store_.finished_artifact_bytes() + running_bytes;
    if (used <= quota) return;
    const std::string reason =
        "the artifacts of all missions exceeded this server's total quota of " + mission::mib_text(quota) +
        "; the oldest finished missions' videos go first, then their snapshots and audio";
    for (const RemovableArtifact& a : store_.removable_artifacts()) {
        if (used <= quota) break;
        // Marked before the file goes: a crash between leaves a file no
        // record counts, never a record that promises a file that is gone.
        store_.mark_artifact_removed(a.mission, a.num, reason);
        std::error_code ec;
        std::filesystem::remove(store_.artifact_dir(a.mission) / a.path, ec);
        if (ec) spdlog::warn("mission {}: {} not removed: {}", a.mission, a.path.string(), ec.message());
        used -= std::min(used, a.bytes);
        spdlog::info("mission {}: artifact {} ({}) removed: over the total artifact quota", a.mission, a.num,
                     a.path.string());
    }
}

}  // namespace plansim::server
