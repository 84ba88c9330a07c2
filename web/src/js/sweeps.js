// View 2: sweeps. The list with progress, a small creation form, and one sweep
// as a heatmap over the target grid per mass ratio (and schedule and
// field-axis values), each cell showing the error after each movement as the
// paper's Tables I and II print it (61:30:17:12:1), coloured by the final
// error; filters; CSV download.
import { get, post, query, csvUrl } from './api.js';
import {
  h, put, documentBox, fmt, fmtTime, field, numberInput, select, num, parseList, clearErrors, showError, stateBadge,
  FINISHED, poller,
} from './dom.js';
import { errorColour, textColourFor, ERROR_SCALE_CM, viridis } from './colour.js';

const STATES = ['queued', 'running', 'succeeded', 'failed', 'cancelled'];
const MAX_FETCH = 20000;

export function progressBar(counts, total) {
  const bar = h('div', { class: 'progress', role: 'progressbar', 'aria-valuemin': 0, 'aria-valuemax': total });
  let done = 0;
  for (const s of ['succeeded', 'failed', 'cancelled', 'running']) {
    const n = (counts && counts[s]) || 0;
    if (s !== 'running') done += n;
    if (n > 0 && total > 0) bar.append(h('span', { class: `seg seg-${s}`, style: `width:${(100 * n) / total}%`, title: `${n} ${s}` }));
  }
  bar.setAttribute('aria-valuenow', done);
  return h('div', { class: 'progress-wrap' }, bar, h('span', { class: 'progress-text' }, `${done} / ${total}`));
}

export function errorsText(errorsCm) {
  return (errorsCm || []).map((e) => (e === null ? '?' : e >= 1 ? Math.round(e) : e >= 0.01 ? Number(e.toPrecision(1)) : 0)).join(':');
}

function buildForm(onSubmit) {
  const i = {
    massRatios: h('input', { type: 'text', name: 'mass_ratios', value: '3, 25', 'data-field': 'axes.mass_ratios', size: 18 }),
    xs: h('input', { type: 'text', name: 'targets_x', value: '-2, -1, 0, 1, 2', 'data-field': 'axes.targets.x_m axes.targets axes', size: 18 }),
    ys: h('input', { type: 'text', name: 'targets_y', value: '-2, -1, 0, 1, 2', 'data-field': 'axes.targets.y_m', size: 18 }),
    movementTime: numberInput('base.movement_time_s', 30, 'base.movement_time_s base'),
    maxServos: numberInput('base.servoing.max_servos', 5, 'base.servoing.max_servos base.servoing'),
    schedule: select('schedule', [
      ['heuristic', 'heuristic'], ['none', 'no updates'], ['both', 'heuristic and no updates'],
    ], 'heuristic', 'axes.schedules base.schedule'),
    eoc: select('base.eoc.mode', [['paper_rule', 'paper rule'], ['always', 'always'], ['off', 'off']], 'paper_rule', 'base.eoc.mode base.eoc'),
  };
  const doc = documentBox('…or paste a sweep document (docs/sweep-format.md)', '{"base": {...}, "axes": {"mass_ratios": [3, 25], ...}}');
  const form = h('form', { class: 'card sweep-form', novalidate: true, autocomplete: 'off' },
    h('h3', {}, 'New sweep'),
    h('div', { class: 'row' },
      field('mass ratios R_M', i.massRatios, 'list'),
      field('targets x', i.xs, 'm, list'),
      field('targets y', i.ys, 'm, list')),
    h('div', { class: 'row' },
      field('movement time', i.movementTime, 's'),
      field('max servos', i.maxServos, 'count'),
      field('schedules', i.schedule),
      field('EOC', i.eoc)),
    doc.el,
    h('div', { class: 'form-error', role: 'alert', hidden: true }),
    h('div', { class: 'actions' }, h('button', { type: 'submit', class: 'primary' }, 'Start sweep'),
      h('span', { class: 'muted small' }, 'The paper\'s Tables I and II: R_M 25 and 3 over the 5 × 5 grid.')));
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
    const axes = {};
    const mr = parseList(i.massRatios.value);
    if (mr) axes.mass_ratios = mr;
    const xs = parseList(i.xs.value);
    const ys = parseList(i.ys.value);
    if (xs || ys) axes.targets = { x_m: xs || [0], y_m: ys || [0], z_m: 0 };
    if (i.schedule.value === 'both') axes.schedules = [{ type: 'heuristic' }, { type: 'none' }];
    const base = {
      movement_time_s: num(i.movementTime),
      servoing: { max_servos: num(i.maxServos) },
      eoc: { mode: i.eoc.value },
    };
    if (i.schedule.value === 'none') base.schedule = { type: 'none' };
    onSubmit(form, JSON.parse(JSON.stringify({ base, axes })));
  });
  return form;
}

function heatmapLegend(what = 'final error') {
  const stops = [];
  for (let k = 0; k <= 10; k++) stops.push(`${viridis(1 - k / 10)} ${k * 10}%`);
  return h('div', { class: 'heat-legend' },
    h('span', {}, `${what}: ${ERROR_SCALE_CM.min} cm`),
    h('span', { class: 'heat-bar', style: `background:linear-gradient(to right, ${stops.join(',')})` }),
    h('span', {}, `${ERROR_SCALE_CM.max} cm (log)`),
    h('span', { class: 'cell-key failed' }, 'failed'),
    h('span', { class: 'cell-key pending' }, 'not run yet'));
}

// The paths of the field axes (docs/sweep-format.md, `axes.fields`) that the
// points carry values of (`fields`), in the spec's order.
function fieldPaths(spec, points) {
  const carried = new Set();
  for (const p of points) for (const k of Object.keys(p.fields || {})) carried.add(k);
  const paths = [];
  const f = spec && spec.axes && spec.axes.fields;
  if (Array.isArray(f)) for (const x of f) if (x && carried.has(x.path) && !paths.includes(x.path)) paths.push(x.path);
  for (const k of carried) if (!paths.includes(k)) paths.push(k);
  return paths;
}

const fieldValue = (p, path) => {
  const v = p.fields ? p.fields[path] : undefined;
  return v === undefined ? null : v;
};

// null first, then ascending
const byValue = (a, b) => (a === b ? 0 : a === null ? -1 : b === null ? 1 : a - b);

// One table per (mass ratio, schedule, field-axis values): rows y descending
// (as the paper draws the plane), columns x ascending.
function heatmaps(points, scheduleLabels, colourBy, paths = []) {
  const groups = new Map();
  for (const p of points) {
    const values = paths.map((path) => fieldValue(p, path));
    const key = JSON.stringify([p.mass_ratio, p.schedule_index, values]);
    if (!groups.has(key)) groups.set(key, { mass_ratio: p.mass_ratio, schedule_index: p.schedule_index, values, points: [] });
    groups.get(key).points.push(p);
  }
  const list = [...groups.values()].sort((a, b) => a.mass_ratio - b.mass_ratio || a.schedule_index - b.schedule_index
    || a.values.reduce((r, v, k) => r || byValue(v, b.values[k]), 0));
  return list.map((g) => {
    const xs = [...new Set(g.points.map((p) => p.target_m[0]))].sort((a, b) => a - b);
    const ys = [...new Set(g.points.map((p) => p.target_m[1]))].sort((a, b) => b - a);
    const cells = new Map();
    for (const p of g.points) {
      const k = `${p.target_m[0]}|${p.target_m[1]}`;
      if (!cells.has(k)) cells.set(k, []);
      cells.get(k).push(p);
    }
    const sched = g.schedule_index >= 0 && scheduleLabels[g.schedule_index] ? `, ${scheduleLabels[g.schedule_index]}` : '';
    const title = [`R_M = ${fmt(g.mass_ratio, 4)}`, ...paths.map((path, k) => `${path} = ${fmt(g.values[k], 4)}`)].join(' · ');
    const attrs = { class: 'heatmap', 'data-mass-ratio': g.mass_ratio };
    if (paths.length) attrs['data-fields'] = JSON.stringify(Object.fromEntries(paths.map((path, k) => [path, g.values[k]])));
    const table = h('table', attrs,
      h('caption', {}, `${title}${sched}`),
      h('thead', {}, h('tr', {}, h('th', { class: 'corner' }, 'y \\ x (m)'), ...xs.map((x) => h('th', {}, fmt(x, 4))))),
      h('tbody', {}, ...ys.map((y) => h('tr', {}, h('th', {}, fmt(y, 4)), ...xs.map((x) => {
        const ps = cells.get(`${x}|${y}`) || [];
        if (ps.length === 0) return h('td', { class: 'cell empty' });
        return h('td', { class: 'cell-multi' }, ...ps.map((p) => cell(p, colourBy)));
      })))));
    return table;
  });
}

// colourBy: 'final' (the final error) or 'first' (ACC_e after the first
// movement; where it stopped early, the distance where it stopped).
function cell(p, colourBy = 'final') {
  const r = p.result;
  const tgt = `target (${fmt(p.target_m[0] * 100, 4)}, ${fmt(p.target_m[1] * 100, 4)}) cm, point ${p.index}`;
  if (p.state === 'failed' || p.error) {
    const e = p.error ? (typeof p.error === 'string' ? p.error : `${p.error.field ? `${p.error.field}: ` : ''}${p.error.error}`) : 'failed';
    return h('div', { class: 'cell failed', title: `${tgt}\n${e}`, 'data-state': 'failed' }, '✕');
  }
  if (!r) return h('div', { class: `cell pending`, title: `${tgt}\n${p.state}`, 'data-state': p.state }, p.state === 'running' ? '…' : '');
  const finalCm = r.final_error_m === null ? null : r.final_error_m * 100;
  const firstCm = r.errors_cm && r.errors_cm.length && r.errors_cm[0] !== null ? r.errors_cm[0] : finalCm;
  const colourCm = colourBy === 'first' ? firstCm : finalCm;
  const text = errorsText(r.errors_cm);
  const mark = r.termination && r.termination !== 'reached' ? h('span', { class: 'term', title: r.termination }, r.termination === 'unreachable' ? 'unreach.' : r.termination.replace('_', ' ')) : null;
  return h('div', {
    class: 'cell done',
    style: `background:${errorColour(colourCm)};color:${textColourFor(colourCm)}`,
    title: `${tgt}\nerrors after each movement: ${(r.errors_cm || []).map((e) => fmt(e)).join(' : ')} cm\nfinal ${fmt(finalCm)} cm, ${r.termination}, ${r.servos} servos, NUM_u ${r.num_updates}, EN_j ${fmt(r.energy_J)} J`,
    'data-state': p.state,
  }, h('span', { class: 'errs' }, text || '–'), mark);
}

export function createSweepsView(root) {
  const listBox = h('div', { class: 'card' }, h('h2', {}, 'Sweeps'));
  const detail = h('div', { class: 'sweep-detail' });
  const form = buildForm(async (f, spec, pasted = false) => {
    try {
      const r = await post('/sweeps', spec);
      location.hash = `#/sweeps/${r.id}`;
    } catch (e) {
      showError(f, e, { general: pasted });
    }
  });
  root.append(h('div', { class: 'two-col' }, h('div', {}, form, listBox), detail));
  let listPoll = null;
  let detailPoll = null;
  let currentId; // undefined: nothing shown yet
  const filters = { state: '', mass_ratio: '', schedule: '' };

  async function refreshList() {
    const r = await get(`/sweeps${query({ limit: 50 })}`);
    const rows = r.items.map((s) => h('tr', { class: String(s.id) === currentId ? 'selected' : '', 'data-id': s.id },
      h('td', {}, h('a', { href: `#/sweeps/${s.id}` }, `#${s.id}`)),
      h('td', {}, stateBadge(s.state)),
      h('td', { class: 'wide-cell' }, progressBar(s.counts, s.total_points)),
      h('td', { class: 'muted small' }, fmtTime(s.created_at))));
    put(listBox, h('h2', {}, 'Sweeps'),
      r.items.length === 0 ? h('p', { class: 'muted' }, 'No sweep yet.')
        : h('table', { class: 'data sweeps-list' },
          h('thead', {}, h('tr', {}, h('th', {}, 'id'), h('th', {}, 'state'), h('th', {}, 'progress'), h('th', {}, 'created'))),
          h('tbody', {}, ...rows)),
      r.total > r.items.length ? h('p', { class: 'muted small' }, `${r.items.length} of ${r.total} shown`) : null);
    return true;
  }

  async function fetchPoints(id) {
    const params = { state: filters.state, mass_ratio: filters.mass_ratio, schedule: filters.schedule };
    const items = [];
    let total = 0;
    for (let offset = 0; offset < MAX_FETCH; offset += 1000) {
      const r = await get(`/sweeps/${id}/results${query({ ...params, limit: 1000, offset })}`);
      items.push(...r.items);
      total = r.total;
      if (items.length >= r.total || r.items.length === 0) break;
    }
    return { items, total };
  }

  function scheduleLabels(spec) {
    const s = spec && spec.axes && spec.axes.schedules;
    if (!Array.isArray(s)) return [];
    return s.map((x, k) => `schedule ${k}: ${x.type}`);
  }

  // The sweep's mass ratios: the spec's list, the aggregates' axis values
  // (points finished so far) and the points shown.
  function massRatioValues(sw, points) {
    const set = new Set();
    const mr = sw.spec && sw.spec.axes && sw.spec.axes.mass_ratios;
    if (Array.isArray(mr)) for (const v of mr) set.add(v);
    const a = sw.aggregates && sw.aggregates.axes;
    if (Array.isArray(a)) {
      const m = a.find((x) => x.axis === 'mass_ratio' || x.axis === 'mass_ratios');
      if (m) for (const v of m.values) if (v.value !== null) set.add(v.value);
    }
    for (const p of points || []) if (p.mass_ratio !== null) set.add(p.mass_ratio);
    return [...set].sort((x, y) => x - y);
  }

  function setMassRatioOptions(f, mrs) {
    const key = mrs.join(',');
    if (f.mrKey === key) return;
    f.mrKey = key;
    const keep = f.mrSel.value;
    put(f.mrSel, h('option', { value: '' }, 'every R_M'), ...mrs.map((m) => h('option', { value: String(m) }, `R_M = ${m}`)));
    f.mrSel.value = keep;
  }

  // The detail's frame (title, filters, CSV link) is built once per sweep; the
  // polling updates only the state, the progress, the aggregates and the maps.
  let frame = null;

  function buildFrame(id, sw) {
    const labels = scheduleLabels(sw.spec);
    const f = { id, labels, spec: sw.spec };
    f.stateSel = select('state', [['', 'every state'], ...STATES.map((s) => [s, s])], filters.state);
    f.mrSel = select('mass_ratio', [['', 'every R_M']], '');
    f.schedSel = labels.length > 1 ? select('schedule', [['', 'every schedule'], ...labels.map((l, k) => [String(k), l])], filters.schedule) : null;
    f.colourSel = select('colour_by', [['final', 'colour: final error'], ['first', 'colour: error after the first movement']], 'final');
    f.legend = h('div', {}, heatmapLegend());
    f.colourSel.addEventListener('change', () => {
      put(f.legend, heatmapLegend(f.colourSel.value === 'first' ? 'first-movement error' : 'final error'));
      if (f.items) put(f.maps, ...heatmaps(f.items, f.labels, f.colourSel.value, fieldPaths(f.spec, f.items)));
    });
    f.csv = h('a', { class: 'button csv', download: `sweep-${id}.csv` }, '⬇ CSV');
    const setCsv = () => f.csv.setAttribute('href', csvUrl(`/sweeps/${id}/results`, { state: filters.state, mass_ratio: filters.mass_ratio, schedule: filters.schedule }));
    setCsv();
    const onFilter = () => {
      filters.state = f.stateSel.value;
      filters.mass_ratio = f.mrSel.value;
      filters.schedule = f.schedSel ? f.schedSel.value : '';
      setCsv();
      restartDetail(id, true);
    };
    for (const s of [f.stateSel, f.mrSel, f.schedSel]) if (s) s.addEventListener('change', onFilter);
    f.head = h('div', { class: 'status-line' });
    f.progress = h('div', {});
    f.agg = h('div', {});
    f.note = h('div', {});
    f.maps = h('div', { class: 'heatmaps' });
    f.card = h('div', { class: 'card', id: 'sweep-detail', 'data-id': id },
      f.head, f.progress, f.agg,
      h('div', { class: 'filters' }, h('span', { class: 'muted' }, 'filter:'), f.stateSel, f.mrSel, f.schedSel, f.colourSel, f.csv),
      f.note, f.legend,
      h('p', { class: 'muted small' }, 'Each cell: the error after each movement in cm (first:servo 1:…), as in the paper\'s Tables I and II. Hover a cell for details.'),
      f.maps);
    put(detail, f.card);
    return f;
  }

  async function showSweep(id) {
    const sw = await get(`/sweeps/${id}`);
    if (currentId !== id) return false;
    const { items, total } = await fetchPoints(id);
    if (currentId !== id) return false;
    if (!frame || frame.id !== id) frame = buildFrame(id, sw);
    const f = frame;
    setMassRatioOptions(f, massRatioValues(sw, filters.mass_ratio ? [] : items));
    f.card.dataset.state = sw.state;
    const cancel = !FINISHED.has(sw.state)
      ? h('button', { type: 'button', class: 'danger small', onclick: async () => {
        try { await post(`/sweeps/${id}/cancel`); restartDetail(id, true); } catch (e) { f.head.append(h("span", { class: "form-error inline" }, e.message)); }
      } }, 'cancel sweep')
      : null;
    put(f.head, h('h2', {}, `Sweep ${id}`), stateBadge(sw.state), cancel);
    put(f.progress, progressBar(sw.counts, sw.total_points));
    const overall = sw.aggregates && sw.aggregates.overall;
    put(f.agg, overall ? h('dl', { class: 'metrics' },
      h('dt', {}, 'points'), h('dd', {}, `${overall.points ?? '–'} (${overall.failed ?? 0} failed)`),
      h('dt', {}, 'reached'), h('dd', {}, overall.share_reached === undefined || overall.share_reached === null ? '–' : `${fmt(100 * overall.share_reached)} %`),
      overall.first_error_m ? [h('dt', {}, 'first-movement error: mean / median / max'),
        h('dd', {}, `${fmt(overall.first_error_m.mean * 100)} / ${fmt(overall.first_error_m.median * 100)} / ${fmt(overall.first_error_m.max * 100)} cm`)] : null,
      overall.final_error_m ? [h('dt', {}, 'final error: mean / max'),
        h('dd', {}, `${fmt(overall.final_error_m.mean * 100)} / ${fmt(overall.final_error_m.max * 100)} cm`)] : null,
      h('dt', {}, 'mean NUM_u, EN_j'), h('dd', {}, `${fmt(overall.mean_num_updates)}, ${fmt(overall.mean_energy_J)} J`)) : '');
    put(f.note, items.length < total ? h('p', { class: 'muted small' }, `showing ${items.length} of ${total} points`) : '');
    f.items = items;
    const maps = heatmaps(items, f.labels, f.colourSel.value, fieldPaths(f.spec, items));
    put(f.maps, ...(maps.length ? maps : [h('p', { class: 'muted' }, 'No point matches the filters.')]));
    f.maps.dataset.points = String(items.length);
    // a big sweep is fetched less often
    f.interval = sw.total_points > 5000 ? 5000 : sw.total_points > 1000 ? 2500 : 1000;
    return !FINISHED.has(sw.state);
  }

  function restartDetail(id, keepFrame = false) {
    if (detailPoll) detailPoll.stop();
    if (!keepFrame) frame = null;
    detailPoll = poller(() => showSweep(id), () => (frame && frame.interval) || 1000, (e) => {
      put(detail, h('div', { class: 'card form-error' }, `Sweep ${id}: ${e.message}`));
      if (detailPoll) detailPoll.stop();
    });
  }

  return {
    enter(params) {
      if (!listPoll) listPoll = poller(refreshList, 2000);
      else refreshList().catch(() => {});
      const id = params[0] || null;
      if (id !== currentId) {
        currentId = id;
        filters.state = '';
        filters.mass_ratio = '';
        filters.schedule = '';
        if (detailPoll) detailPoll.stop();
        frame = null;
        put(detail);
        if (id) restartDetail(id);
        else detail.append(h('div', { class: 'card muted' }, 'Choose a sweep from the list, or start one.'));
      }
    },
    leave() {
      if (listPoll) listPoll.stop();
      listPoll = null;
      if (detailPoll) detailPoll.stop();
      currentId = undefined;
    },
  };
}
