#pragma once
// `floatarm study --report FILE`: the provenance of a study run (command, UTC
// date, commit, wall and CPU time, load) and the refit report written from it
// (the markdown itself is study::refit_report_markdown). The retune report of
// a multi-objective study takes the same provenance (retune_report_writer.hpp).

#include <chrono>
#include <string>
#include <vector>

#include "floatarm/study/evaluation_cache.hpp"
#include "floatarm/study/refit_report.hpp"
#include "floatarm/study/study.hpp"

namespace floatarm::server::cli {

// Taken when the command starts, so the report can state the whole run's times and load.
class StudyRunClock {
 public:
  StudyRunClock();
  double wall_s() const;
  double cpu_s() const;  // process user + system time since the start; < 0 when unknown
  const std::string& load_at_start() const { return load_at_start_; }

 private:
  std::chrono::steady_clock::time_point start_;
  double cpu_start_s_;
  std::string load_at_start_;
};

// What a report written now says of how it was made: the command
// (`floatarm study --report <path> <spec_path>`), the UTC date, the commit, the
// machine and load, the times since `clock` started, and the scenarios asked
// of the study's cache and simulated.
study::ReportProvenance report_provenance(const std::string& path, const std::string& spec_path, unsigned threads,
                                          const StudyRunClock& clock, std::uint64_t scenarios_requested,
                                          std::uint64_t scenarios_computed);

// Re-runs the study's sweeps with the paper's and the fitted coefficients
// through `cache` (the study's, so every point is a hit) and writes the report
// to `path`. `spec_path` is the study file as given on the command line.
void write_study_report(const std::string& path, const std::string& spec_path, const study::StudySpec& spec,
                        const study::StudyResult& result, const std::vector<study::EvaluationRecord>& records,
                        study::InMemoryEvaluationCache& cache, unsigned threads, const StudyRunClock& clock);

}  // namespace floatarm::server::cli
