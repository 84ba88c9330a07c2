#pragma once
// The cancellation flag of sweeps and studies is core's (core/cancellation.hpp):
// one flag reaches from whoever wants a sweep or a study to stop (a signal
// handler, an HTTP request, a test) through the workers, which check it between
// points and between objective evaluations, down to each running scenario,
// which checks it between control periods.

#include "floatarm/core/cancellation.hpp"

namespace floatarm::study {

using core::CancellationToken;

}  // namespace floatarm::study
