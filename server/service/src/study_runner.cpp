#include "floatarm/server/service/study_runner.hpp"

#include <exception>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/study_documents.hpp"
#include "floatarm/server/service/stored_evaluations.hpp"
#include "store_retry.hpp"
#include "floatarm/study/study.hpp"

namespace floatarm::server::service {
namespace {

std::vector<study::Coefficient> coefficient_names(const study::StudySpec& spec) {
  std::vector<const study::SweepSpec*> sweeps = {&spec.training};
  if (spec.validation) sweeps.push_back(&*spec.validation);
  std::vector<study::Coefficient> names;
  for (const study::CoefficientSpec& c : study::resolve_coefficients(spec.coefficients, sweeps)) {
    names.push_back(c.name);
  }
  return names;
}

}  // namespace

StudyRun run_stored_study(store::Store& store, const store::StudyRow& row, study::GridRunner& grids,
                          const study::CancellationToken& cancel) {
  StudyRun run;
  try {
    const study::StudySpec spec = codec::decode_study(row.spec_json);
    StoredEvaluations evaluations(store, row.id, store::claim_of(row), coefficient_names(spec),
                                  cancel);
    study::StudyOptions options;
    options.store = &evaluations;
    options.cancel = &cancel;
    options.grid_runner = &grids;
    const study::StudyResult result = study::run_study(spec, options);
    if (result.cancelled &&
        !until_the_store_answers(cancel, [&] { return store.study_cancel_requested(row.id); })) {
      run.interrupted = true;  // the shutdown: the rows stay, the next start resumes
      return run;
    }
    run.outcome.state = result.cancelled ? store::State::Cancelled : store::State::Succeeded;
    run.outcome.result_json = codec::encode_study_result(result);
  } catch (const StoreAway&) {
    // Stopped while the database was away: not the study's failure. Its
    // rows stay; the next claim (here or elsewhere) resumes it.
    run.interrupted = true;
  } catch (const StudyTakenBack&) {
    // Another claim holds the study since this one's lease passed: it goes
    // on from the rows; this driver records nothing more.
    run.interrupted = true;
  } catch (const core::SpecError& e) {
    run.outcome.state = store::State::Failed;
    run.outcome.error = e.what();
    run.outcome.error_field = e.field();
  } catch (const std::exception& e) {
    run.outcome.state = store::State::Failed;
    run.outcome.error = e.what();
  }
  return run;
}

}  // namespace floatarm::server::service
