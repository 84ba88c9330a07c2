#pragma once
// The OpenAPI document `floatarm serve` serves at /api/v1/openapi.json: the
// hand-written contract (server/http/openapi.json) with the lists that belong
// to the study tables (study/coefficients.hpp, study/optimizer_spec.hpp) filled
// in from them, so the document and the code cannot disagree. The contract
// marks each list with extension members, replaced where they stand:
//
//   "x-floatarm-enum": "coefficients" | "algorithms"
//       -> "enum": the table's names, in its order (and null at the end when
//          the schema is "nullable": true, as OpenAPI 3.0.3 asks);
//   "x-floatarm-properties": "coefficients", "x-floatarm-property": <schema>
//       -> "properties": one member per coefficient, each a copy of <schema>.
//          A plain schema (no "$ref", whose siblings OpenAPI 3.0 ignores) is
//          also given the coefficient's meaning as its description and the
//          paper's value as its default.

#include <string>
#include <string_view>

namespace floatarm::server::codec {

// The served text (2-space indented JSON). Throws ParseError for a contract
// that is not JSON and std::invalid_argument for a marker it does not know.
std::string openapi_document(std::string_view contract);

}  // namespace floatarm::server::codec
