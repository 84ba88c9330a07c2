#include "floatarm/study/evaluation_cache.hpp"

namespace floatarm::study {

std::optional<core::ScenarioResult> InMemoryEvaluationCache::find(const std::string& key) {
  std::lock_guard lock(mutex_);
  const auto it = entries_.find(key);
  if (it == entries_.end()) {
    ++misses_;
    return std::nullopt;
  }
  ++hits_;
  return it->second;
}

void InMemoryEvaluationCache::store(const std::string& key, const core::ScenarioResult& result) {
  std::lock_guard lock(mutex_);
  entries_.emplace(key, result);  // an existing entry stays: same key, same result
}

std::uint64_t InMemoryEvaluationCache::hits() const {
  std::lock_guard lock(mutex_);
  return hits_;
}

std::uint64_t InMemoryEvaluationCache::misses() const {
  std::lock_guard lock(mutex_);
  return misses_;
}

std::size_t InMemoryEvaluationCache::size() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

void InMemoryEvaluationCache::clear() {
  std::lock_guard lock(mutex_);
  entries_.clear();
  hits_ = 0;
  misses_ = 0;
}

}  // namespace floatarm::study
