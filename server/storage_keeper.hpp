// The storage limits of a shared server over what has finished: the missions
// beyond --max-missions or older than --retention are deleted whole, and
// when the artifacts of all missions exceed --artifact-quota-total the files
// of the oldest finished missions go first (videos, then snapshots and
// audio), their records kept and marked removed, so the API can answer 410
// and say why. Queued and running missions are never touched: the store
// offers only final ones.
#pragma once

#include <chrono>
#include <cstdint>

#include "server/store/mission_store.hpp"

namespace plansim::server {

struct StorageLimits {
    std::uint64_t artifact_quota_total_bytes = 0;  // 0: none
    std::int64_t max_missions = 0;                 // 0: none
    std::chrono::seconds retention{0};             // 0: kept for ever
};

class StorageKeeper {
public:
    StorageKeeper(MissionStore& store, StorageLimits limits) : store_(store), limits_(limits) {}

    // `running_bytes`: what the missions still running hold now, which
    // counts against the total quota but is not removed.
    void sweep(std::uint64_t running_bytes);

private:
    void expire_missions();
    void enforce_total_quota(std::uint64_t running_bytes);

    MissionStore& store_;
    StorageLimits limits_;
};

}  // namespace plansim::server
