// GET /api/v1/coefficients: the coefficients a study may fit and the NLopt
// algorithms it may run, as the study tables have them, so a client (the
// dashboard's forms) builds its choices from the server.

#include "floatarm/server/service/service.hpp"

namespace floatarm::server::service {

codec::CoefficientTables Service::coefficient_tables() const {
  codec::CoefficientTables tables;
  tables.coefficients = study::kCoefficientTable;
  tables.algorithms = study::kAlgorithmTable;
  return tables;
}

}  // namespace floatarm::server::service
