#include "floatarm/study/evaluation_store.hpp"

#include <stdexcept>

namespace floatarm::study {

std::vector<EvaluationRecord> InMemoryEvaluationStore::load() {
  std::lock_guard lock(mutex_);
  return records_;
}

void InMemoryEvaluationStore::append(const EvaluationRecord& record) {
  std::lock_guard lock(mutex_);
  if (record.index != records_.size()) {
    throw std::logic_error("evaluation " + std::to_string(record.index) + " appended after " +
                           std::to_string(records_.size()) + " records");
  }
  records_.push_back(record);
}

void InMemoryEvaluationStore::discard_from(std::uint64_t index) {
  std::lock_guard lock(mutex_);
  if (index < records_.size()) records_.resize(index);
}

std::size_t InMemoryEvaluationStore::size() const {
  std::lock_guard lock(mutex_);
  return records_.size();
}

}  // namespace floatarm::study
