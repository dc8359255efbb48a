#include "server/store/event_batcher.hpp"

#include <spdlog/spdlog.h>

namespace plansim::server {

EventBatcher::EventBatcher(MissionStore& store, std::function<void()> on_written)
    : store_(store),
      on_written_(std::move(on_written)),
      writer_([this](std::stop_token stop) { write_loop(stop); }) {}

EventBatcher::~EventBatcher() {
    flush();
    writer_.request_stop();
}

void EventBatcher::add(EventWrite write) {
    {
        std::lock_guard lock(mutex_);
        pending_.push_back(std::move(write));
        ++added_;
    }
    added_cv_.notify_one();
}

void EventBatcher::flush() {
    std::unique_lock lock(mutex_);
    std::uint64_t target = added_;
    written_cv_.wait(lock, [&] { return written_ >= target; });
}

void EventBatcher::write_loop(std::stop_token stop) {
    for (;;) {
        std::vector<EventWrite> batch;
        {
            std::unique_lock lock(mutex_);
            if (!added_cv_.wait(lock, stop, [&] { return !pending_.empty(); })) return;
            batch.swap(pending_);
        }
        try {
            store_.write_events(batch);
        } catch (const std::exception& e) {
            spdlog::error("{} event(s) not stored: {}", batch.size(), e.what());
        }
        {
            std::lock_guard lock(mutex_);
            written_ += batch.size();
        }
        written_cv_.notify_all();
        if (on_written_) on_written_();
    }
}

}  // namespace plansim::server
