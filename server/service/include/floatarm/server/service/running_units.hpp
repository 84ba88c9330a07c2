#pragma once
// The stop tokens of the units the workers are running, by what a cancel
// names: a job's id, a sweep's id (each of its running points), a study's id.
// A cancel or a shutdown cancels them; each running scenario reads its token
// between control periods (core::RunLimits), so it stops within milliseconds.
// Thread-safe.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>

#include "floatarm/study/cancellation.hpp"

namespace floatarm::server::service {

enum class UnitKind { Job, Sweep, Study };

class RunningUnits {
 public:
  // Registered while it lives.
  class Registration {
   public:
    Registration(RunningUnits& units, UnitKind kind, std::int64_t id)
        : units_(units), key_(kind, id), token_(std::make_shared<study::CancellationToken>()) {
      std::lock_guard lock(units_.mutex_);
      at_ = units_.tokens_.emplace(key_, token_);
    }
    ~Registration() {
      std::lock_guard lock(units_.mutex_);
      units_.tokens_.erase(at_);
    }
    Registration(const Registration&) = delete;
    Registration& operator=(const Registration&) = delete;

    const study::CancellationToken& token() const { return *token_; }
    void cancel() { token_->cancel(); }

   private:
    using Key = std::tuple<UnitKind, std::int64_t>;
    RunningUnits& units_;
    Key key_;
    std::shared_ptr<study::CancellationToken> token_;
    std::multimap<Key, std::shared_ptr<study::CancellationToken>>::iterator at_;
  };

  // Every running unit of that kind and id (a sweep: all its running points).
  void cancel(UnitKind kind, std::int64_t id) {
    std::lock_guard lock(mutex_);
    const auto [first, last] = tokens_.equal_range({kind, id});
    for (auto it = first; it != last; ++it) it->second->cancel();
  }

  void cancel_all() {
    std::lock_guard lock(mutex_);
    for (auto& [key, token] : tokens_) token->cancel();
  }

 private:
  std::mutex mutex_;
  std::multimap<std::tuple<UnitKind, std::int64_t>, std::shared_ptr<study::CancellationToken>>
      tokens_;
};

}  // namespace floatarm::server::service
