#pragma once
// Studies, their evaluations and results as the text and rows the store
// keeps, for callers that see no JSON library (the service). Decoders throw
// ParseError or core::SpecError naming the field.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "floatarm/server/store/rows.hpp"
#include "floatarm/study/coefficients.hpp"
#include "floatarm/study/evaluation_store.hpp"
#include "floatarm/study/study.hpp"

namespace floatarm::server::codec {

// A study document as `floatarm study` reads it (its "threads" is the CLI's
// and is not kept), submitted to a server that runs at most `max_points`
// points per sweep: its sweeps' lists are held to that while the text is
// parsed (as decode_sweep_submission's).
study::StudySpec decode_study_submission(std::string_view text, std::uint64_t max_points);
// The stored form: every field written out, and read back.
std::string encode_study(const study::StudySpec& study);
study::StudySpec decode_study(std::string_view text);

// Fitted against the paper's coefficients, on training and validation.
std::string encode_study_result(const study::StudyResult& result);

// An evaluation as the store's row and back: coefficients in the study's
// order with 17 significant digits (a resumed study compares them bit for
// bit), the objective's components as their document.
store::EvaluationRow evaluation_row(const study::EvaluationRecord& record);
study::EvaluationRecord evaluation_record(const store::EvaluationRow& row);
// One evaluation with its coefficients by name (a study's best so far).
std::string encode_evaluation(const study::EvaluationRecord& record,
                              const std::vector<study::Coefficient>& names);

}  // namespace floatarm::server::codec
