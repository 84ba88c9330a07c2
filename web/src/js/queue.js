// View 4: the queue. Jobs, sweeps and studies by state, with cancel.
import { get, post, query } from './api.js';
import { h, put, fmt, fmtTime, stateBadge, FINISHED, poller } from './dom.js';
import { progressBar } from './sweeps.js';

const STATES = ['queued', 'running', 'succeeded', 'failed', 'cancelled'];

const KINDS = {
  jobs: {
    title: 'Jobs',
    link: (x) => `#/run/${x.id}`,
    row: (x) => [
      x.state === 'failed' && x.error ? h('span', { class: 'muted small', title: typeof x.error === 'string' ? x.error : x.error.error }, typeof x.error === 'string' ? x.error : x.error.error) : (x.summary
        ? `${x.summary.termination}, ${fmt(x.summary.final_error_m * 100)} cm, ${x.summary.servos} servos, NUM_u ${x.summary.num_updates}`
        : '–'),
    ],
    head: ['created', 'attempts', 'result'],
    cells: (x, rest) => [fmtTime(x.created_at), x.attempts ?? '–', ...rest],
  },
  sweeps: {
    title: 'Sweeps',
    link: (x) => `#/sweeps/${x.id}`,
    head: ['created', 'points'],
    cells: (x) => [fmtTime(x.created_at), progressBar(x.counts, x.total_points)],
  },
  studies: {
    title: 'Studies',
    link: (x) => `#/studies/${x.id}`,
    head: ['created', 'evaluations', 'best J'],
    cells: (x) => [fmtTime(x.created_at), `${x.evaluations ?? 0} / ${x.maxeval ?? '–'}`, fmt(x.best_objective, 4)],
  },
};

export function createQueueView(root) {
  const health = h('div', { class: 'card health' });
  const sections = {};
  const selected = { jobs: 'active', sweeps: 'active', studies: 'active' };
  root.append(health);
  for (const kind of Object.keys(KINDS)) {
    sections[kind] = h('div', { class: 'card queue-section', 'data-kind': kind });
    root.append(sections[kind]);
  }
  let poll = null;

  async function counts(kind) {
    const c = {};
    await Promise.all(STATES.map(async (s) => {
      const r = await get(`/${kind}${query({ state: s, limit: 1 })}`);
      c[s] = r.total;
    }));
    return c;
  }

  async function items(kind) {
    const sel = selected[kind];
    if (sel === 'active') {
      const [q, r] = await Promise.all([
        get(`/${kind}${query({ state: 'running', limit: 100 })}`),
        get(`/${kind}${query({ state: 'queued', limit: 100 })}`),
      ]);
      return { items: [...r.items, ...q.items], total: r.total + q.total };
    }
    return get(`/${kind}${query({ state: sel === 'all' ? '' : sel, limit: 100 })}`);
  }

  async function renderKind(kind) {
    const k = KINDS[kind];
    const [c, list] = await Promise.all([counts(kind), items(kind)]);
    const all = STATES.reduce((a, s) => a + (c[s] || 0), 0);
    const chip = (value, label, n) => h('button', {
      type: 'button', class: `chip ${selected[kind] === value ? 'on' : ''}`, 'data-state': value,
      onclick: () => { selected[kind] = value; renderKind(kind); },
    }, `${label} (${n})`);
    const rows = list.items.map((x) => h('tr', { 'data-id': x.id, 'data-state': x.state },
      h('td', {}, h('a', { href: k.link(x) }, `#${x.id}`)),
      h('td', {}, stateBadge(x.state)),
      ...k.cells(x, k.row ? k.row(x) : []).map((v) => h('td', {}, v)),
      h('td', {}, FINISHED.has(x.state) ? null : h('button', {
        type: 'button', class: 'danger small', 'data-action': 'cancel',
        onclick: async (ev) => {
          ev.target.disabled = true;
          try {
            await post(`/${kind}/${x.id}/cancel`);
          } catch (e) {
            ev.target.after(h('span', { class: 'form-error inline' }, e.message));
          }
          renderKind(kind);
        },
      }, 'cancel'))));
    put(sections[kind], 
      h('h2', {}, k.title),
      h('div', { class: 'chips' },
        chip('active', 'queued + running', (c.queued || 0) + (c.running || 0)),
        ...STATES.map((s) => chip(s, s, c[s] || 0)),
        chip('all', 'all', all)),
      list.items.length === 0 ? h('p', { class: 'muted' }, 'None.')
        : h('table', { class: 'data' },
          h('thead', {}, h('tr', {}, h('th', {}, 'id'), h('th', {}, 'state'), ...k.head.map((x) => h('th', {}, x)), h('th', {}, ''))),
          h('tbody', {}, ...rows)),
      list.total > list.items.length ? h('p', { class: 'muted small' }, `${list.items.length} of ${list.total} shown`) : null);
  }

  async function refresh() {
    const hl = await get('/health');
    put(health, h('h2', {}, 'Server'), h('dl', { class: 'metrics' },
      h('dt', {}, 'status'), h('dd', {}, hl.status),
      h('dt', {}, 'version'), h('dd', {}, hl.version ?? '–'),
      h('dt', {}, 'workers'), h('dd', {}, hl.workers ?? '–'),
      h('dt', {}, 'units queued / running / limit'),
      h('dd', { 'data-metric': 'queue' }, hl.queue ? `${hl.queue.queued} / ${hl.queue.running} / ${hl.queue.limit}` : '–')));
    await Promise.all(Object.keys(KINDS).map(renderKind));
    return true;
  }

  return {
    enter() {
      if (!poll) poll = poller(refresh, 2500, (e) => put(health, h('div', { class: 'form-error' }, e.message)));
    },
    leave() {
      if (poll) poll.stop();
      poll = null;
    },
  };
}
