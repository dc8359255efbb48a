// Missions report events faster than one committed transaction each can
// keep up with when many run at once (every commit takes the store's lock).
// The batcher queues them and a writer thread commits whatever has queued
// in one transaction. Nothing is lost that was answered: the API reads
// events (and statuses) only from the store, so a client never sees one
// before it is committed.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "server/store/mission_store.hpp"

namespace plansim::server {

class EventBatcher {
public:
    // `on_written` runs on the writer thread after each committed batch.
    EventBatcher(MissionStore& store, std::function<void()> on_written);
    ~EventBatcher();  // writes what is queued, then stops
    EventBatcher(const EventBatcher&) = delete;
    EventBatcher& operator=(const EventBatcher&) = delete;

    void add(EventWrite write);
    // Returns once everything added before the call is committed.
    void flush();

private:
    void write_loop(std::stop_token stop);

    MissionStore& store_;
    std::function<void()> on_written_;
    std::mutex mutex_;
    std::condition_variable_any added_cv_;
    std::condition_variable written_cv_;
    std::vector<EventWrite> pending_;
    std::uint64_t added_ = 0, written_ = 0;
    std::jthread writer_;
};

}  // namespace plansim::server
