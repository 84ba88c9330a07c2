#pragma once
// The evaluation cache: results of scenarios computed before, keyed by
// scenario_key(spec) (canonical_spec.hpp: the complete spec and
// kEvaluationVersion). Only successful runs are stored; a run that threw is
// recomputed next time.
//
// Contract: find() and store() are called concurrently from the sweep's worker
// threads, so every implementation must be thread-safe. A result stored under a
// key is never changed (storing it again is harmless: same key, same bits).

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

#include "floatarm/core/scenario_result.hpp"

namespace floatarm::study {

class EvaluationCache {
 public:
  virtual ~EvaluationCache() = default;
  virtual std::optional<core::ScenarioResult> find(const std::string& key) = 0;
  virtual void store(const std::string& key, const core::ScenarioResult& result) = 0;
};

// In-process, unbounded, mutex-protected. Counts hits and misses of find().
class InMemoryEvaluationCache final : public EvaluationCache {
 public:
  std::optional<core::ScenarioResult> find(const std::string& key) override;
  void store(const std::string& key, const core::ScenarioResult& result) override;

  std::uint64_t hits() const;
  std::uint64_t misses() const;
  std::size_t size() const;
  void clear();  // drops the entries and zeroes the counts

 private:
  mutable std::mutex mutex_;
  std::unordered_map<std::string, core::ScenarioResult> entries_;
  std::uint64_t hits_ = 0;
  std::uint64_t misses_ = 0;
};

}  // namespace floatarm::study
