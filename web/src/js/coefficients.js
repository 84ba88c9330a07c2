// The coefficients of the §9.1 heuristic and the NLopt algorithms a study may
// run, as the server's study tables have them (GET /api/v1/coefficients,
// docs/api.md). The schedule editor and the study form are built from them,
// so the dashboard holds no copy of a name, a paper value, a bound or an
// algorithm.
import { get } from './api.js';

let pending = null;

// {coefficients: [{name, symbol, paper, lower, upper, unit, equation, meaning}],
//  algorithms: [{name, nlopt, kind, stochastic, min_dimension, description}],
//  default_algorithm}; fetched once per page (again after a failure).
export function coefficientTables() {
  if (!pending) {
    pending = get('/coefficients').catch((e) => {
      pending = null;
      throw e;
    });
  }
  return pending;
}

// A coefficient's row by name (undefined for a name the server does not have).
export function coefficientNamed(tables, name) {
  return tables.coefficients.find((c) => c.name === name);
}

// What a coefficient is called on screen: the paper's symbol (T_last).
export function symbolOf(tables, name) {
  const c = coefficientNamed(tables, name);
  return c ? c.symbol : name;
}

// Its meaning and equation, for a tooltip.
export function meaningOf(c) {
  return `${c.meaning} (${c.equation})`;
}
