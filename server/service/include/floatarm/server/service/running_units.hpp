#pragma once
// The units this process's workers are running: each with its stop token,
// found by what a cancel names (a job's id, a sweep's id: each of its running
// points, a study's id), and with the claim that holds it, whose lease the
// heartbeat renews (worker_pool.hpp). A cancel, a shutdown or a lost lease
// cancels the token; each running scenario reads it between control periods
// (core::RunLimits), so it stops within milliseconds. Thread-safe.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>
#include <vector>

#include "floatarm/server/store/rows.hpp"
#include "floatarm/study/cancellation.hpp"

namespace floatarm::server::service {

enum class UnitKind { Job, Sweep, Study };

class RunningUnits {
  struct Entry {
    study::CancellationToken token;
    store::HeldUnit held;
  };

 public:
  // Registered while it lives.
  class Registration {
   public:
    // `held`: the unit and claim the heartbeat renews.
    Registration(RunningUnits& units, UnitKind kind, std::int64_t id, store::HeldUnit held)
        : units_(units), key_(kind, id), entry_(std::make_shared<Entry>()) {
      entry_->held = std::move(held);
      std::lock_guard lock(units_.mutex_);
      at_ = units_.entries_.emplace(key_, entry_);
    }
    ~Registration() {
      std::lock_guard lock(units_.mutex_);
      units_.entries_.erase(at_);
    }
    Registration(const Registration&) = delete;
    Registration& operator=(const Registration&) = delete;

    const study::CancellationToken& token() const { return entry_->token; }
    void cancel() { entry_->token.cancel(); }

   private:
    RunningUnits& units_;
    std::tuple<UnitKind, std::int64_t> key_;
    std::shared_ptr<Entry> entry_;
    std::multimap<std::tuple<UnitKind, std::int64_t>, std::shared_ptr<Entry>>::iterator at_;
  };

  // Every running unit of that kind and id (a sweep: all its running points).
  void cancel(UnitKind kind, std::int64_t id) {
    std::lock_guard lock(mutex_);
    const auto [first, last] = entries_.equal_range({kind, id});
    for (auto it = first; it != last; ++it) it->second->token.cancel();
  }

  void cancel_all() {
    std::lock_guard lock(mutex_);
    for (auto& [key, entry] : entries_) entry->token.cancel();
  }

  // What the heartbeat renews: each running unit's claim, and a way to stop it.
  struct Held {
    store::HeldUnit unit;
    std::shared_ptr<Entry> entry;
    void cancel() const { entry->token.cancel(); }
  };
  std::vector<Held> held() {
    std::lock_guard lock(mutex_);
    std::vector<Held> out;
    out.reserve(entries_.size());
    for (auto& [key, entry] : entries_) out.push_back(Held{entry->held, entry});
    return out;
  }

 private:
  std::mutex mutex_;
  std::multimap<std::tuple<UnitKind, std::int64_t>, std::shared_ptr<Entry>> entries_;
};

}  // namespace floatarm::server::service
