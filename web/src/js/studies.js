// View 3: studies (NLopt refits of the §9.1 heuristic). Creation form
// (coefficients and bounds, algorithm, grids, objective), a live convergence
// plot, the paper's against the fitted coefficients, Figs. 14–16 for both
// through POST /heuristics, and a stop button.
import { get, post, query } from './api.js';
import {
  h, put, documentBox, fmt, fmtTime, field, numberInput, select, num, parseList, clearErrors, showError, stateBadge,
  FINISHED, poller,
} from './dom.js';
import { coefficientNamed, meaningOf, symbolOf } from './coefficients.js';
import { plot, destroy, PALETTE } from './plots.js';

// The form's preset, the project's default study (examples/studies/default-study.json):
// which coefficients are ticked. Their names, paper values, bounds and the
// algorithms come from the server (coefficients.js).
const DEFAULT_FIT = new Set(['a0', 'a1', 'k0', 'c0']);

// The objective of an evaluation or best record: a number, or {value, components}.
function objectiveOf(e) {
  if (!e) return null;
  const o = e.objective;
  if (o && typeof o === 'object') return o.value ?? null;
  return typeof o === 'number' ? o : null;
}

function gridFields(prefix, label, defaults) {
  const i = {
    mr: h('input', { type: 'text', name: `${prefix}.mass_ratios`, value: defaults.mr, size: 16, 'data-field': `${prefix}.axes.mass_ratios` }),
    xs: h('input', { type: 'text', name: `${prefix}.x_m`, value: defaults.xs, size: 16, 'data-field': `${prefix}.axes.targets.x_m ${prefix}.axes.targets ${prefix}.axes ${prefix}` }),
    ys: h('input', { type: 'text', name: `${prefix}.y_m`, value: defaults.ys, size: 16, 'data-field': `${prefix}.axes.targets.y_m` }),
  };
  const el = h('div', { class: 'row' }, field(`${label} R_M`, i.mr, 'list'), field('targets x', i.xs, 'm, list'), field('targets y', i.ys, 'm, list'));
  return {
    el,
    read(base) {
      const axes = {};
      const mr = parseList(i.mr.value);
      if (mr) axes.mass_ratios = mr;
      const xs = parseList(i.xs.value);
      const ys = parseList(i.ys.value);
      if (xs || ys) axes.targets = { x_m: xs || [0], y_m: ys || [0], z_m: 0 };
      return { base, axes };
    },
  };
}

// tables: coefficientTables().
function buildForm(tables, onSubmit) {
  const training = gridFields('training', 'training', { mr: '3, 5, 10, 25, 50, 100', xs: '-2, -1, 0, 1, 2', ys: '-2, -1, 0, 1, 2' });
  const validation = gridFields('validation', 'validation', { mr: '4, 15, 75', xs: '-1.5, -0.5, 0.5, 1.5', ys: '-1.5, -0.5, 0.5, 1.5' });
  const useValidation = h('input', { type: 'checkbox', name: 'use_validation', checked: true });
  const movementTime = numberInput('movement_time_s', 30, 'training.base.movement_time_s training.base');
  const maxServos = numberInput('max_servos', 5, 'training.base.servoing.max_servos');

  const rows = {};
  const coeffTable = h('table', { class: 'data coeff-form', 'data-field': 'coefficients' },
    h('thead', {}, h('tr', {}, ...['fit', 'coefficient', 'paper', 'lower', 'upper', 'start'].map((x) => h('th', {}, x)))),
    h('tbody', {}, ...tables.coefficients.map((c) => {
      const r = {
        fit: h('input', { type: 'checkbox', name: `fit.${c.name}`, checked: DEFAULT_FIT.has(c.name) }),
        lower: numberInput(`${c.name}.lower`, c.lower, '', { size: 6 }),
        upper: numberInput(`${c.name}.upper`, c.upper, '', { size: 6 }),
        start: numberInput(`${c.name}.start`, c.paper, '', { size: 6 }),
      };
      rows[c.name] = r;
      return h('tr', { 'data-name': c.name },
        h('td', {}, r.fit), h('td', { title: meaningOf(c) }, c.symbol), h('td', { class: 'num' }, c.paper),
        h('td', { class: 'field' }, r.lower), h('td', { class: 'field' }, r.upper), h('td', { class: 'field' }, r.start));
    })));

  const errSel = select('objective.error', [['first_movement', 'after the first movement'], ['final', 'final']], 'first_movement', 'objective.error objective');
  const statSel = select('objective.statistic', [['mean', 'mean'], ['p90', 'p90'], ['max', 'max']], 'mean', 'objective.statistic');
  const wU = numberInput('objective.num_updates_weight_m', 0, 'objective.num_updates_weight_m');
  const wE = numberInput('objective.energy_weight_m_per_J', 0, 'objective.energy_weight_m_per_J');
  const wS = numberInput('objective.servos_weight_m', 0, 'objective.servos_weight_m');
  const algo = select('optimizer.algorithm', tables.algorithms.map((a) => [a.name, a.name]), tables.default_algorithm,
    'optimizer.algorithm optimizer');
  for (const [k, a] of tables.algorithms.entries()) {
    algo.options[k].title = `${a.kind}${a.stochastic ? ', stochastic' : ''}: ${a.description}`;
  }
  const maxeval = numberInput('optimizer.maxeval', 200, 'optimizer.maxeval');
  const maxtime = numberInput('optimizer.maxtime_s', 0, 'optimizer.maxtime_s');
  const xtol = numberInput('optimizer.xtol_rel', 1e-4, 'optimizer.xtol_rel');
  const seed = numberInput('optimizer.seed', 1, 'optimizer.seed');

  const doc = documentBox('…or paste a study document (docs/sweep-format.md, "Study")', '{"training": {...}, "coefficients": {...}, "optimizer": {...}}');
  const form = h('form', { class: 'card study-form', novalidate: true, autocomplete: 'off' },
    h('fieldset', {}, h('legend', {}, 'Grids'),
      training.el,
      h('label', { class: 'field check' }, useValidation, h('span', {}, 'validation grid (paper vs fitted are compared on it)')),
      validation.el,
      h('div', { class: 'row' }, field('movement time', movementTime, 's'), field('max servos', maxServos, 'count'))),
    h('fieldset', {}, h('legend', {}, 'Coefficients (eqs 43–50) and bounds'), h('div', { class: 'field' }, coeffTable)),
    h('fieldset', {}, h('legend', {}, 'Objective'),
      h('div', { class: 'row' }, field('error', errSel), field('statistic', statSel)),
      h('div', { class: 'row' }, field('w_u', wU, 'm / update'), field('w_E', wE, 'm / J'), field('w_s', wS, 'm / servo'))),
    h('fieldset', {}, h('legend', {}, 'Optimiser (NLopt)'),
      h('div', { class: 'row' }, field('algorithm', algo), field('max evaluations', maxeval, 'count'),
        field('max time', maxtime, 's, 0 = none'), field('xtol_rel', xtol, '–'), field('seed', seed, '–'))),
    doc.el,
    h('div', { class: 'form-error', role: 'alert', hidden: true }),
    h('div', { class: 'actions' }, h('button', { type: 'submit', class: 'primary' }, 'Start study'),
      h('span', { class: 'muted small' }, 'Defaults: the project\'s default study (docs/study.md).')));
  useValidation.addEventListener('change', () => { validation.el.hidden = !useValidation.checked; });

  form.addEventListener('submit', (ev) => {
    ev.preventDefault();
    clearErrors(form);
    let pasted;
    try {
      pasted = doc.read();
    } catch (e) {
      showError(form, e);
      return;
    }
    if (pasted !== undefined) {
      onSubmit(form, pasted, true);
      return;
    }
    const base = { movement_time_s: num(movementTime), servoing: { max_servos: num(maxServos) } };
    const coefficients = [];
    for (const { name: c } of tables.coefficients) {
      const r = rows[c];
      for (const k of ['lower', 'upper', 'start']) r[k].dataset.field = '';
      if (!r.fit.checked) continue;
      const idx = coefficients.length;
      // the codec names coefficients by their index in the list form
      r.lower.dataset.field = `coefficients[${idx}].lower coefficients[${idx}] coefficients.${c}.lower coefficients.${c}`;
      r.upper.dataset.field = `coefficients[${idx}].upper coefficients.${c}.upper`;
      r.start.dataset.field = `coefficients[${idx}].start coefficients.${c}.start`;
      coefficients.push({ name: c, lower: num(r.lower), upper: num(r.upper), start: num(r.start) });
    }
    const spec = {
      training: training.read(base),
      coefficients,
      objective: {
        error: errSel.value, statistic: statSel.value,
        num_updates_weight_m: num(wU), energy_weight_m_per_J: num(wE), servos_weight_m: num(wS),
      },
      optimizer: { algorithm: algo.value, maxeval: num(maxeval), maxtime_s: num(maxtime), xtol_rel: num(xtol), seed: num(seed) },
    };
    if (useValidation.checked) spec.validation = validation.read(base);
    onSubmit(form, JSON.parse(JSON.stringify(spec)));
  });
  return form;
}

// Figs. 14–16 through POST /heuristics for the paper's and the fitted coefficients.
const FIG14_RM = Array.from({ length: 101 }, (_, k) => k);
const FIG15_DE = Array.from({ length: 41 }, (_, k) => 5 * k);

async function heuristicCurves(coefficients, rm16, de16) {
  const points = [
    ...FIG14_RM.map((m) => ({ mass_ratio: m, delta_e_percent: 100 })),
    ...FIG15_DE.map((d) => ({ mass_ratio: 3, delta_e_percent: d })),
    { mass_ratio: rm16, delta_e_percent: de16 },
  ];
  const body = { points };
  if (coefficients) body.coefficients = coefficients;
  const r = await post('/heuristics', body);
  const p = r.points;
  const last = p[p.length - 1];
  return {
    tu: p.slice(0, FIG14_RM.length).map((x) => x.t_u_base_percent),
    kt: p.slice(FIG14_RM.length, FIG14_RM.length + FIG15_DE.length).map((x) => x.k_t),
    times: last.times_percent || [],
    refK: last.reference_k_percent || [],
    unshifted: last.unshifted_percent || [],
  };
}

// Fig. 16 as the paper draws it: S_u against the reference k (eq 48's steps
// k = T_u + iΔk), eq 46's unshifted curve and the shifted, final instants
// (eqs 49–50), for every coefficient set on one x (the union of their k).
// `sets`: [{curves, style: {label, color, dash}}]. Null when some set's
// instants are not one per reference k (then Fig. 16 falls back to S_u
// against the update number).
function fig16AgainstK(sets) {
  for (const { curves: c } of sets) {
    if (c.refK.length === 0 || c.times.length !== c.refK.length || c.unshifted.length !== c.refK.length) return null;
  }
  const xs = [...new Set(sets.flatMap(({ curves: c }) => c.refK))].sort((a, b) => a - b);
  const at = (ks, vs) => {
    const m = new Map(ks.map((k, i) => [k, vs[i]]));
    return xs.map((x) => (m.has(x) ? m.get(x) : null));
  };
  const series = [];
  const data = [xs];
  for (const { curves: c, style } of sets) {
    series.push({ label: `${style.label}: eq 46 (unshifted)`, color: style.color, width: 1.5, dash: [2, 3], spanGaps: true });
    data.push(at(c.refK, c.unshifted));
    series.push({ label: `${style.label}: S_u (shifted)`, color: style.color, width: 2, dash: style.dash, points: true, line: true, spanGaps: true });
    data.push(at(c.refK, c.times));
  }
  return { series, data, points: xs.length };
}

// tables: coefficientTables(), for the form and the coefficient labels.
export function createStudiesView(root, tables) {
  const listBox = h('div', { class: 'card' }, h('h2', {}, 'Studies'));
  const detail = h('div', { class: 'study-detail' });
  const form = buildForm(tables, async (f, spec, pasted = false) => {
    try {
      const r = await post('/studies', spec);
      location.hash = `#/studies/${r.id}`;
    } catch (e) {
      showError(f, e, { general: pasted });
    }
  });
  const formDetails = h('details', { class: 'new-study' }, h('summary', {}, 'New study…'), form);
  root.append(h('div', { class: 'two-col' }, h('div', {}, listBox, formDetails), detail));

  let listPoll = null;
  let cur = null;

  async function refreshList() {
    const r = await get(`/studies${query({ limit: 50 })}`);
    put(listBox, h('h2', {}, 'Studies'),
      r.items.length === 0 ? h('p', { class: 'muted' }, 'No study yet.')
        : h('table', { class: 'data studies-list' },
          h('thead', {}, h('tr', {}, ...['id', 'state', 'evaluations', 'best J', 'created'].map((x) => h('th', {}, x)))),
          h('tbody', {}, ...r.items.map((s) => h('tr', { class: cur && String(s.id) === cur.id ? 'selected' : '' },
            h('td', {}, h('a', { href: `#/studies/${s.id}` }, `#${s.id}`)),
            h('td', {}, stateBadge(s.state)),
            h('td', {}, `${s.evaluations ?? 0} / ${s.maxeval ?? '–'}`),
            h('td', {}, fmt(s.best_objective, 4)),
            h('td', { class: 'muted small' }, fmtTime(s.created_at)))))));
    return true;
  }

  function stop() {
    if (!cur) return;
    if (cur.poll) cur.poll.stop();
    destroy(cur.conv);
    for (const p of cur.figs) destroy(p);
    cur = null;
    put(detail);
  }

  function open(id) {
    stop();
    put(detail);
    const c = {
      id, evals: [], after: undefined, conv: null, figs: [], log: false, bestKey: null, figsAt: 0,
      head: h('div', { class: 'status-line' }),
      info: h('div', {}),
      convBox: h('div', { class: 'plot', 'data-plot': 'convergence' }),
      coeffBox: h('div', {}),
      resultBox: h('div', {}),
      figBox: h('div', { class: 'figs' }),
    };
    cur = c;
    const logBox = h('input', { type: 'checkbox', name: 'log_scale' });
    logBox.addEventListener('change', () => {
      c.log = logBox.checked;
      drawConvergence(c, true);
    });
    const rm16 = numberInput('fig16.mass_ratio', 3, '', { size: 5 });
    const de16 = numberInput('fig16.delta_e_percent', 100, '', { size: 5 });
    const redraw = h('button', { type: 'button', class: 'small', onclick: () => drawFigs(c, true) }, 'redraw');
    c.rm16 = rm16;
    for (const el of [rm16, de16]) el.addEventListener('change', () => drawFigs(c, true));
    c.de16 = de16;
    detail.append(h('div', { class: 'card', id: 'study-detail', 'data-id': id },
      c.head, c.info,
      h('h3', {}, 'Convergence'),
      h('label', { class: 'field check inline' }, logBox, h('span', {}, 'log scale')),
      c.convBox,
      h('h3', {}, 'Coefficients: the paper\'s against the fitted'), c.coeffBox,
      c.resultBox),
    h('div', { class: 'card' },
      h('h3', {}, 'The heuristic with the paper\'s and the fitted coefficients (Figs. 14–16)'),
      h('div', { class: 'row fig16-controls' }, h('span', { class: 'muted small' }, 'Fig. 16 at'), field('R_M', rm16, '–'), field('Δe', de16, '%'), redraw),
      c.figBox));
    c.poll = poller(() => tick(c), 1000, (e) => {
      put(c.info, h('div', { class: 'form-error' }, `Study ${id}: ${e.message}`));
    });
  }

  async function tick(c) {
    const st = await get(`/studies/${c.id}`);
    if (cur !== c) return false;
    // new evaluations since the last poll
    for (;;) {
      const r = await get(`/studies/${c.id}/evaluations${query({ after: c.after, limit: 1000 })}`);
      if (cur !== c) return false;
      c.evals.push(...r.items);
      if (r.next_after !== undefined && r.next_after !== null) c.after = r.next_after;
      else if (r.items.length) c.after = r.items[r.items.length - 1].index;
      if (r.items.length < 1000) break;
    }
    c.study = st;
    renderHead(c, st);
    drawConvergence(c, false);
    renderCoefficients(c, st);
    renderResult(c, st);
    await drawFigs(c, false);
    return !FINISHED.has(st.state);
  }

  function renderHead(c, st) {
    const stopBtn = !FINISHED.has(st.state) && st.cancel_requested
      ? h('span', { class: 'muted' }, 'stopping at the next evaluation…')
      : !FINISHED.has(st.state)
      ? h('button', { type: 'button', class: 'danger', name: 'stop', onclick: async (ev) => {
        ev.target.disabled = true;
        try { await post(`/studies/${c.id}/cancel`); } catch (e) { c.head.append(h('span', { class: 'form-error inline' }, e.message)); }
      } }, '■ stop')
      : null;
    put(c.head, h('h2', {}, `Study ${c.id}`), stateBadge(st.state), stopBtn);
    const best = objectiveOf(st.best);
    put(c.info, h('dl', { class: 'metrics' },
      h('dt', {}, 'evaluations'), h('dd', { 'data-metric': 'evaluations' }, `${st.evaluations ?? c.evals.length} / ${st.maxeval ?? '–'}`),
      h('dt', {}, 'best objective J'), h('dd', {}, best === null ? fmt(st.best_objective, 5) : fmt(best, 5)),
      h('dt', {}, 'started'), h('dd', {}, fmtTime(st.started_at)),
      st.finished_at ? [h('dt', {}, 'finished'), h('dd', {}, fmtTime(st.finished_at))] : null));
  }

  function drawConvergence(c, rebuild) {
    const xs = [];
    const ys = [];
    const best = [];
    let b = Infinity;
    for (const e of c.evals) {
      const v = e.failed ? null : objectiveOf(e);
      xs.push(e.index);
      const ok = v !== null && Number.isFinite(v) && (!c.log || v > 0);
      ys.push(ok ? v : null);
      if (ok && v < b) b = v;
      best.push(Number.isFinite(b) ? b : null);
    }
    const data = [xs, ys, best];
    c.convBox.dataset.evaluations = String(xs.length);
    if (c.conv && !rebuild) {
      c.conv.setData(data);
      return;
    }
    destroy(c.conv);
    put(c.convBox);
    c.conv = plot(c.convBox, {
      xIntegers: true, xLabel: 'evaluation', yLabel: 'objective J (m)', yLog: c.log, height: 240,
      series: [
        { label: 'objective', color: PALETTE[0], points: true, pointSize: 6, value: (u, v) => fmt(v, 5) },
        { label: 'best so far', color: PALETTE[1], stepped: true, width: 2, value: (u, v) => fmt(v, 5) },
      ],
      data,
    });
  }

  function fittedArray(st) {
    const co = st.coefficients;
    if (!co) return null;
    if (Array.isArray(co.best)) return co.best;
    if (st.best && st.best.coefficients) return co.names.map((n) => st.best.coefficients[n]);
    return null;
  }

  function renderCoefficients(c, st) {
    const co = st.coefficients;
    if (!co || !Array.isArray(co.names)) {
      put(c.coeffBox, h('p', { class: 'muted' }, 'No coefficients reported.'));
      return;
    }
    const fit = fittedArray(st);
    const label = FINISHED.has(st.state) ? 'fitted' : 'best so far';
    put(c.coeffBox, h('table', { class: 'data coeff-table', id: 'coefficient-table' },
      h('thead', {}, h('tr', {}, ...['coefficient', 'paper', 'start', 'lower', 'upper', label, 'change'].map((x) => h('th', {}, x)))),
      h('tbody', {}, ...co.names.map((n, k) => {
        const p = co.paper ? co.paper[k] : coefficientNamed(tables, n)?.paper;
        const f = fit ? fit[k] : null;
        const change = f === null || f === undefined || !p ? '–' : `${f >= p ? '+' : ''}${fmt(100 * (f - p) / Math.abs(p), 3)} %`;
        return h('tr', { 'data-name': n },
          h('td', {}, symbolOf(tables, n)),
          h('td', { class: 'num' }, fmt(p, 5)),
          h('td', { class: 'num' }, fmt(co.start && co.start[k], 5)),
          h('td', { class: 'num' }, fmt(co.lower && co.lower[k], 5)),
          h('td', { class: 'num' }, fmt(co.upper && co.upper[k], 5)),
          h('td', { class: 'num strong' }, fmt(f, 5)),
          h('td', { class: 'num muted' }, change));
      }))));
  }

  function renderResult(c, st) {
    const r = st.result;
    if (!r) {
      put(c.resultBox);
      return;
    }
    const rep = (x) => (x && x.objective ? `${fmt(x.objective.value, 5)} m` + (x.failed ? ' (failed)' : '') : '–');
    const tr = r.training || {};
    const va = r.validation || {};
    put(c.resultBox, h('h3', {}, 'Result'),
      h('p', {}, `NLopt: ${r.result ?? '–'}${r.polish_result ? `, polish: ${r.polish_result}` : ''}${r.message ? ` — ${r.message}` : ''}${r.cancelled ? ' (stopped)' : ''}`),
      h('table', { class: 'data', id: 'objective-table' },
        h('thead', {}, h('tr', {}, h('th', {}, 'objective J'), h('th', {}, 'paper'), h('th', {}, 'fitted'))),
        h('tbody', {},
          h('tr', {}, h('td', {}, 'training'), h('td', { class: 'num' }, rep(tr.paper)), h('td', { class: 'num' }, rep(tr.fitted))),
          r.validation ? h('tr', {}, h('td', {}, 'validation'), h('td', { class: 'num' }, rep(va.paper)), h('td', { class: 'num' }, rep(va.fitted))) : null)));
  }

  async function drawFigs(c, force) {
    const st = c.study;
    if (!st) return;
    const fit = fittedArray(st);
    const key = JSON.stringify([fit, c.rm16.value, c.de16.value, st.state]);
    const now = Date.now();
    if (!force && c.figs.length) {
      if (key === c.bestKey) return;
      if (!FINISHED.has(st.state) && now - c.figsAt < 3000) return;
    }
    c.bestKey = key;
    c.figsAt = now;
    const rm = Number(c.rm16.value) || 0;
    const de = Number(c.de16.value) || 0;
    let fitted = null;
    if (fit && st.coefficients) {
      fitted = {};
      st.coefficients.names.forEach((n, k) => { fitted[n] = fit[k]; });
    }
    let paper;
    let mine = null;
    try {
      paper = await heuristicCurves(null, rm, de);
      if (fitted) mine = await heuristicCurves(fitted, rm, de);
    } catch (e) {
      put(c.figBox, h('div', { class: 'form-error' }, `heuristics: ${e.message}`));
      return;
    }
    if (cur !== c) return;
    for (const p of c.figs) destroy(p);
    c.figs = [];
    const mkBox = (name) => {
      const b = h('div', { class: 'plot fig', 'data-plot': name });
      c.figBox.append(b);
      return b;
    };
    put(c.figBox);
    const sPaper = { label: 'paper', color: PALETTE[0], width: 2 };
    const sFit = { label: FINISHED.has(st.state) ? 'fitted' : 'best so far', color: PALETTE[1], width: 2, dash: [6, 3] };
    c.figs.push(plot(mkBox('fig14'), {
      title: 'Fig. 14: T_u against R_M (eq 43)', xLabel: 'mass ratio R_M', yLabel: 'T_u (% of T)', height: 200,
      series: mine ? [sPaper, sFit] : [sPaper], data: mine ? [FIG14_RM, paper.tu, mine.tu] : [FIG14_RM, paper.tu],
    }));
    c.figs.push(plot(mkBox('fig15'), {
      title: 'Fig. 15: k_T against Δe (eq 44)', xLabel: 'Δe (% of arm length)', yLabel: 'k_T', height: 200,
      series: mine ? [sPaper, sFit] : [sPaper], data: mine ? [FIG15_DE, paper.kt, mine.kt] : [FIG15_DE, paper.kt],
    }));
    const sets = [{ curves: paper, style: sPaper }];
    if (mine) sets.push({ curves: mine, style: sFit });
    const title16 = `Fig. 16: update instants at R_M = ${rm}, Δe = ${de} % (eqs 46–50)`;
    const wrap16 = h('div', { class: 'fig-wrap' });
    c.figBox.append(wrap16);
    const box16 = h('div', { class: 'plot fig', 'data-plot': 'fig16' });
    wrap16.append(box16);
    const byK = fig16AgainstK(sets);
    if (byK) {
      box16.dataset.xAxis = 'reference k (% of T)';
      box16.dataset.points = String(byK.points);
      c.figs.push(plot(box16, {
        title: title16, xLabel: 'reference k (% of T)', yLabel: 'S_u (% of T)', height: 240,
        series: byK.series, data: byK.data,
      }));
    } else {
      // the instants are not one per reference k: S_u against the update number
      const n = Math.max(...sets.map((x) => x.curves.times.length));
      const ks = Array.from({ length: n }, (_, k) => k + 1);
      const pad = (a) => ks.map((k) => (k <= a.length ? a[k - 1] : null));
      box16.dataset.xAxis = 'update k';
      box16.dataset.points = String(n);
      c.figs.push(plot(box16, {
        title: title16, xIntegers: true, xLabel: 'update k', yLabel: 'S_u (% of T)', height: 240,
        series: sets.map((x) => ({ ...x.style, points: true, line: true })),
        data: [ks, ...sets.map((x) => pad(x.curves.times))],
      }));
      wrap16.append(h('p', { class: 'muted small fig-note' },
        'The final instants are not one per reference k here, so they are drawn against the update number, without eq 46\'s curve.'));
    }
  }

  return {
    enter(params) {
      if (!listPoll) listPoll = poller(refreshList, 2000);
      else refreshList().catch(() => {});
      const id = params[0] || null;
      if (id && (!cur || cur.id !== id)) open(id);
      if (!id) {
        stop();
        formDetails.open = true;
        put(detail, h('div', { class: 'card muted' }, 'Choose a study from the list, or start one.'));
      }
    },
    leave() {
      if (listPoll) listPoll.stop();
      listPoll = null;
      stop();
    },
  };
}
