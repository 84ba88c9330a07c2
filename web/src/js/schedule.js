// The update-schedule editor (docs/scenario.md "Schedules",
// docs/update-schedule.md), shared by the scenario and sweep forms. The
// heuristic's coefficients, their paper values and units come from the
// server's tables (coefficients.js).
import { h, field, numberInput, select, num } from './dom.js';
import { meaningOf } from './coefficients.js';

// tables: coefficientTables(); path: the codec path of the schedule
// ("schedule", "base.schedule").
export function scheduleEditor(tables, path, name = 'schedule') {
  const coefficients = tables.coefficients;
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
  for (const c of coefficients) {
    coeff[c.name] = numberInput(`${name}.coefficients.${c.name}`, c.paper, `${path}.coefficients.${c.name}`, { size: 5 });
  }
  const shift = select(`${name}.negative_shift`, [
    ['stretch', 'stretch (keep T_u and T_last)'],
    ['shift_later', 'shift later (eq 50 as printed)'],
  ], 'stretch', `${path}.negative_shift`);

  const single = h('div', { class: 'sched-params', 'data-kind': 'single' }, field('at', at, '% of T'));
  const fixed = h('div', { class: 'sched-params', 'data-kind': 'fixed' },
    field('from', start, '%'), field('every', every, '%'), field('until', until, '%'));
  const heuristic = h('div', { class: 'sched-params coeffs', 'data-kind': 'heuristic' },
    ...coefficients.map((c) => field(c.symbol, coeff[c.name], c.unit, meaningOf(c))),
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
          const values = {};
          for (const c of coefficients) {
            const v = num(coeff[c.name]);
            if (v !== undefined) values[c.name] = v;
          }
          return { type: 'heuristic', coefficients: values, negative_shift: shift.value };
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
        for (const c of coefficients) if (s.coefficients && c.name in s.coefficients) coeff[c.name].value = s.coefficients[c.name];
        if (s.negative_shift) shift.value = s.negative_shift;
      }
      sync();
    },
  };
}
