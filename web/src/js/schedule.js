// The update-schedule editor (docs/scenario.md "Schedules",
// docs/update-schedule.md), shared by the scenario and sweep forms.
import { h, field, numberInput, select, num } from './dom.js';

export const PAPER_COEFFICIENTS = {
  a0: 55, a1: 35, a2: 15, k0: 1.2, k1: 0.002, c0: 25, c1: 60, divisor: 20, t_last: 96,
};
export const COEFFICIENT_NAMES = Object.keys(PAPER_COEFFICIENTS);
export const DEFAULT_BOUNDS = {
  a0: [20, 65], a1: [0, 35], a2: [1, 100], k0: [0.5, 2.0], k1: [-0.002, 0.002],
  c0: [1, 60], c1: [20, 90], divisor: [5, 60], t_last: [80, 100],
};
const COEFFICIENT_UNITS = {
  a0: '%', a1: '%', a2: '–', k0: '–', k1: '1/%', c0: '%', c1: '%', divisor: '–', t_last: '%',
};

// path: the codec path of the schedule ("schedule", "base.schedule").
export function scheduleEditor(path, name = 'schedule') {
  const type = select(`${name}.type`, [
    ['heuristic', 'heuristic (§9.1, eqs 43–50)'],
    ['fixed', 'fixed: every … % from … %'],
    ['single', 'single update'],
    ['none', 'no updates'],
  ], 'heuristic', `${path}.type ${path}`);

  const at = numberInput(`${name}.at_percent`, 80, `${path}.at_percent`);
  const start = numberInput(`${name}.start_percent`, 80, `${path}.start_percent`);
  const every = numberInput(`${name}.every_percent`, 2.5, `${path}.every_percent`);
  const until = numberInput(`${name}.until_percent`, 97.5, `${path}.until_percent`);
  const coeff = {};
  for (const c of COEFFICIENT_NAMES) {
    coeff[c] = numberInput(`${name}.coefficients.${c}`, PAPER_COEFFICIENTS[c], `${path}.coefficients.${c}`, { size: 5 });
  }
  const shift = select(`${name}.negative_shift`, [
    ['stretch', 'stretch (keep T_u and T_last)'],
    ['shift_later', 'shift later (eq 50 as printed)'],
  ], 'stretch', `${path}.negative_shift`);

  const single = h('div', { class: 'sched-params', 'data-kind': 'single' }, field('at', at, '% of T'));
  const fixed = h('div', { class: 'sched-params', 'data-kind': 'fixed' },
    field('from', start, '%'), field('every', every, '%'), field('until', until, '%'));
  const heuristic = h('div', { class: 'sched-params coeffs', 'data-kind': 'heuristic' },
    ...COEFFICIENT_NAMES.map((c) => field(c === 't_last' ? 'T_last' : c, coeff[c], COEFFICIENT_UNITS[c])),
    h('div', { class: 'wide' }, field('negative shift', shift)));

  const el = h('div', { class: 'schedule-editor' }, field('schedule', type), single, fixed, heuristic);
  function sync() {
    for (const p of el.querySelectorAll('.sched-params')) p.hidden = p.dataset.kind !== type.value;
  }
  type.addEventListener('change', sync);
  sync();

  return {
    el,
    read() {
      switch (type.value) {
        case 'none':
          return { type: 'none' };
        case 'single':
          return { type: 'single', at_percent: num(at) };
        case 'fixed':
          return { type: 'fixed', start_percent: num(start), every_percent: num(every), until_percent: num(until) };
        default: {
          const coefficients = {};
          for (const c of COEFFICIENT_NAMES) {
            const v = num(coeff[c]);
            if (v !== undefined) coefficients[c] = v;
          }
          return { type: 'heuristic', coefficients, negative_shift: shift.value };
        }
      }
    },
    set(s) {
      if (!s || !s.type) return;
      type.value = s.type;
      if (s.type === 'single') at.value = s.at_percent;
      if (s.type === 'fixed') {
        start.value = s.start_percent;
        every.value = s.every_percent;
        until.value = s.until_percent;
      }
      if (s.type === 'heuristic') {
        for (const c of COEFFICIENT_NAMES) if (s.coefficients && c in s.coefficients) coeff[c].value = s.coefficients[c];
        if (s.negative_shift) shift.value = s.negative_shift;
      }
      sync();
    },
  };
}
