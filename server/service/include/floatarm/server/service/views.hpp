#pragma once
// Stored rows as the API's JSON (docs/api.md): one function per resource.

#include <string>

#include "floatarm/server/codec/json.hpp"
#include "floatarm/server/store/store.hpp"
#include "floatarm/study/sweep_grid.hpp"

namespace floatarm::server::service {

// "2026-12-15T02:10:00.123Z", or null for 0 (not yet).
codec::Json time_json(store::TimeMs ms);

codec::Json job_json(const store::JobRow& row, bool detail);
codec::Json sweep_json(const store::SweepRow& row);
codec::Json point_json(const store::PointRow& row);
std::string points_csv(const std::vector<store::PointRow>& rows);
codec::Json study_json(const store::StudyRow& row, bool detail);
codec::Json evaluation_json(const store::EvaluationRow& row, const codec::Json& coefficient_names);

template <class Row, class View>
codec::Json page_json(const store::PageOf<Row>& page, const store::Page& request, View&& view) {
  codec::Json items = codec::Json::array();
  for (const Row& row : page.items) items.push_back(view(row));
  return {{"items", std::move(items)}, {"total", page.total}, {"limit", request.limit},
          {"offset", request.offset}};
}

}  // namespace floatarm::server::service
