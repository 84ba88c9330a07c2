// Animated replay of a job's trajectory in the inertial plane (the paper's
// Figs. 7–9, 17, 18): the base, the arm as the polyline chain_m gives for each
// sample (base origin, joints, end-effector), the target, the end-effector's
// path, the arm at each update instant, and a time scrubber with the update
// instants and movement starts marked on it.
import { h, put } from './dom.js';

const SVG = 'http://www.w3.org/2000/svg';

function s(tag, attrs = {}) {
  const el = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
  return el;
}

function lowerBound(xs, t) {
  let lo = 0;
  let hi = xs.length - 1;
  if (t <= xs[0]) return 0;
  if (t >= xs[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (xs[mid] <= t) lo = mid;
    else hi = mid;
  }
  return lo;
}

export class Replay {
  // traj: the trajectory JSON of GET /jobs/{id}/trajectory.
  constructor(container, traj, { onTime } = {}) {
    this.traj = traj;
    this.onTime = onTime;
    const col = (name) => traj.columns.indexOf(name);
    const it = col('time_s');
    this.times = traj.rows.map((r) => r[it]);
    this.movementOf = traj.rows.map((r) => r[col('movement')]);
    this.phiCol = col('base_phi_rad');
    // chain_m[k]: base origin, each joint axis, end-effector. A joint that sits
    // at the base origin (or on the previous point) adds nothing to draw.
    // A sample whose state was not finite has an empty chain (or nulls): it
    // shows the last drawable one.
    const finite = (c) => Array.isArray(c) && c.length >= 2 && c.every((p) => p && Number.isFinite(p[0]) && Number.isFinite(p[1]));
    let last = null;
    this.chain = (traj.chain_m || []).map((c) => {
      if (finite(c)) last = c.filter((p, i) => i === 0 || Math.hypot(p[0] - c[i - 1][0], p[1] - c[i - 1][1], (p[2] || 0) - (c[i - 1][2] || 0)) > 1e-9);
      return last;
    });
    const firstGood = this.chain.find((c) => c);
    this.chain = this.chain.map((c) => c || firstGood || [[0, 0, 0], [0, 0, 0]]);
    this.n = this.times.length;
    this.index = 0;
    this.playing = false;
    this.speed = 5;

    const updates = [];
    const starts = [];
    for (const m of traj.movements || []) {
      starts.push(m.start_time_s);
      for (const t of m.update_times_s || []) updates.push(t);
    }
    this.updates = updates;
    this.starts = starts;

    this.build(container);
    this.draw();
  }

  bounds() {
    let x0 = Infinity;
    let x1 = -Infinity;
    let y0 = Infinity;
    let y1 = -Infinity;
    const add = (p) => {
      if (!p || p[0] === null || p[1] === null) return;
      x0 = Math.min(x0, p[0]);
      x1 = Math.max(x1, p[0]);
      y0 = Math.min(y0, p[1]);
      y1 = Math.max(y1, p[1]);
    };
    for (const c of this.chain) for (const p of c) add(p);
    add(this.traj.target_m);
    // room for the base square around its origin
    const r = this.baseHalfSize(0);
    for (const c of this.chain) {
      const b = c[0];
      add([b[0] - r, b[1] - r]);
      add([b[0] + r, b[1] + r]);
    }
    const pad = 0.4;
    x0 = Math.floor(x0 - pad);
    y0 = Math.floor(y0 - pad);
    x1 = Math.ceil(x1 + pad);
    y1 = Math.ceil(y1 + pad);
    return { x0, y0, x1, y1 };
  }

  // The base as a square whose edge holds the arm's mount (the paper's base:
  // 2 m × 2 m with the shoulder 1 m from its centre); half-size 0.5 m when the
  // first joint is at the base origin.
  baseHalfSize(k) {
    const c = this.chain[k];
    if (!c) return 0.5;
    for (let i = 1; i < c.length - 1; i++) {
      const d = Math.hypot(c[i][0] - c[0][0], c[i][1] - c[0][1]);
      if (d > 1e-6) return d;
    }
    return 0.5;
  }

  build(container) {
    const b = this.bounds();
    this.b = b;
    const w = b.x1 - b.x0;
    const ht = b.y1 - b.y0;
    // inertial y up: SVG y = -y
    const svg = s('svg', {
      viewBox: `${b.x0} ${-b.y1} ${w} ${ht}`,
      class: 'replay-svg',
      role: 'img',
      'aria-label': 'replay of the base and the arm in the inertial plane',
      preserveAspectRatio: 'xMidYMid meet',
    });
    const grid = s('g', { class: 'grid' });
    for (let x = b.x0; x <= b.x1; x += 1) {
      grid.append(s('line', { x1: x, y1: -b.y0, x2: x, y2: -b.y1, class: x === 0 ? 'axis' : '' }));
      if (x > b.x0 && x < b.x1) {
        const t = s('text', { x: x + 0.04, y: -b.y0 - 0.08, class: 'tick' });
        t.textContent = `${x}`;
        grid.append(t);
      }
    }
    for (let y = b.y0; y <= b.y1; y += 1) {
      grid.append(s('line', { x1: b.x0, y1: -y, x2: b.x1, y2: -y, class: y === 0 ? 'axis' : '' }));
      if (y > b.y0 && y < b.y1) {
        const t = s('text', { x: b.x0 + 0.06, y: -y - 0.06, class: 'tick' });
        t.textContent = `${y}`;
        grid.append(t);
      }
    }
    const unit = s('text', { x: b.x1 - 0.08, y: -b.y0 - 0.08, class: 'tick unit', 'text-anchor': 'end' });
    unit.textContent = 'x, y (m)';
    grid.append(unit);
    svg.append(grid);

    const pts = (arr) => arr.map((p) => `${p[0]},${-p[1]}`).join(' ');
    const eePath = this.chain.map((c) => c[c.length - 1]);
    const basePath = this.chain.map((c) => c[0]);
    this.eePath = eePath;
    svg.append(s('polyline', { points: pts(basePath), class: 'base-path' }));
    svg.append(s('polyline', { points: pts(eePath), class: 'ee-path-full' }));
    this.eeDone = s('polyline', { points: '', class: 'ee-path' });
    svg.append(this.eeDone);

    // the arm at each update instant (thin), as the paper's stroboscopic figures
    const ghosts = s('g', { class: 'ghosts' });
    for (const t of this.updates) {
      const k = this.sampleAtOrAfter(t);
      const c = this.chain[k];
      ghosts.append(s('polyline', { points: pts(c.slice(1)), class: 'ghost-arm' }));
      const e = c[c.length - 1];
      ghosts.append(s('circle', { cx: e[0], cy: -e[1], r: 0.045, class: 'update-dot' }));
    }
    svg.append(ghosts);

    const tg = this.traj.target_m;
    const target = s('g', { class: 'target' });
    target.append(s('circle', { cx: tg[0], cy: -tg[1], r: 0.12 }));
    target.append(s('line', { x1: tg[0] - 0.2, y1: -tg[1], x2: tg[0] + 0.2, y2: -tg[1] }));
    target.append(s('line', { x1: tg[0], y1: -tg[1] - 0.2, x2: tg[0], y2: -tg[1] + 0.2 }));
    svg.append(target);

    this.base = s('polygon', { class: 'base' });
    this.baseCentre = s('circle', { r: 0.05, class: 'base-centre' });
    this.mount = s('line', { class: 'mount' });
    this.arm = s('polyline', { class: 'arm' });
    this.joints = s('g', { class: 'joints' });
    this.ee = s('circle', { r: 0.07, class: 'ee' });
    svg.append(this.base, this.mount, this.baseCentre, this.arm, this.joints, this.ee);

    this.play = h('button', { type: 'button', class: 'play', onclick: () => this.toggle() }, '▶ play');
    this.scrub = h('input', {
      type: 'range', min: 0, max: Math.max(0, this.n - 1), step: 1, value: 0,
      class: 'scrubber', 'aria-label': 'time',
    });
    this.scrub.addEventListener('input', () => {
      this.pause();
      this.seek(Number(this.scrub.value));
    });
    const speed = h('select', { class: 'speed', 'aria-label': 'speed' },
      ...[1, 2, 5, 10, 30].map((v) => h('option', { value: v, selected: v === this.speed }, `${v}×`)));
    speed.addEventListener('change', () => { this.speed = Number(speed.value); });
    this.label = h('span', { class: 'replay-time' });

    const t0 = this.times[0];
    const t1 = this.times[this.n - 1] || 1;
    const ticks = h('div', { class: 'scrub-ticks', 'aria-hidden': 'true' });
    const pos = (t) => `${(100 * (t - t0)) / (t1 - t0 || 1)}%`;
    for (const t of this.starts) ticks.append(h('span', { class: 'tick-start', style: `left:${pos(t)}`, title: `movement starts at ${t} s` }));
    for (const t of this.updates) ticks.append(h('span', { class: 'tick-update', style: `left:${pos(t)}`, title: `update at ${t} s` }));

    const legend = h('div', { class: 'legend' },
      h('span', { class: 'lg lg-arm' }, 'arm'),
      h('span', { class: 'lg lg-base' }, 'base'),
      h('span', { class: 'lg lg-path' }, 'end-effector path'),
      h('span', { class: 'lg lg-ghost' }, 'arm at update instants'),
      h('span', { class: 'lg lg-target' }, 'target'));

    this.el = h('div', { class: 'replay' },
      h('div', { class: 'replay-canvas' }, svg),
      h('div', { class: 'replay-controls' }, this.play, speed,
        h('div', { class: 'scrub-wrap' }, this.scrub, ticks), this.label),
      legend);
    container.append(this.el);
  }

  sampleAtOrAfter(t) {
    let k = lowerBound(this.times, t);
    if (this.times[k] < t - 1e-9 && k + 1 < this.n) k += 1;
    return k;
  }

  seek(k) {
    this.index = Math.max(0, Math.min(this.n - 1, k));
    this.scrub.value = String(this.index);
    this.draw();
  }

  draw() {
    const k = this.index;
    const c = this.chain[k];
    if (!c) return;
    const b0 = c[0];
    const r = this.baseHalfSize(k);
    let phi = 0;
    if (this.phiCol >= 0) phi = this.traj.rows[k][this.phiCol] || 0;
    const cs = Math.cos(phi);
    const sn = Math.sin(phi);
    const corners = [[-r, -r], [r, -r], [r, r], [-r, r]].map(([x, y]) => [b0[0] + cs * x - sn * y, b0[1] + sn * x + cs * y]);
    this.base.setAttribute('points', corners.map((p) => `${p[0]},${-p[1]}`).join(' '));
    this.baseCentre.setAttribute('cx', b0[0]);
    this.baseCentre.setAttribute('cy', -b0[1]);
    const arm = c.slice(1);
    if (arm.length) {
      this.mount.setAttribute('x1', b0[0]);
      this.mount.setAttribute('y1', -b0[1]);
      this.mount.setAttribute('x2', arm[0][0]);
      this.mount.setAttribute('y2', -arm[0][1]);
    }
    this.arm.setAttribute('points', arm.map((p) => `${p[0]},${-p[1]}`).join(' '));
    put(this.joints, ...arm.slice(0, -1).map((p) => s('circle', { cx: p[0], cy: -p[1], r: 0.06 })));
    const e = c[c.length - 1];
    this.ee.setAttribute('cx', e[0]);
    this.ee.setAttribute('cy', -e[1]);
    this.eeDone.setAttribute('points', this.eePath.slice(0, k + 1).map((p) => `${p[0]},${-p[1]}`).join(' '));
    const t = this.times[k];
    const tg = this.traj.target_m;
    const err = Math.hypot(e[0] - tg[0], e[1] - tg[1], (e[2] || 0) - (tg[2] || 0));
    this.label.textContent = `t = ${t.toFixed(2)} s · movement ${this.movementOf[k] + 1} · error ${(100 * err).toFixed(1)} cm`;
    if (this.onTime) this.onTime(t);
  }

  toggle() {
    if (this.playing) this.pause();
    else this.start();
  }

  start() {
    if (this.n < 2) return;
    if (this.index >= this.n - 1) this.seek(0);
    this.playing = true;
    this.play.textContent = '❚❚ pause';
    let last = performance.now();
    let simT = this.times[this.index];
    const step = (now) => {
      if (!this.playing) return;
      simT += ((now - last) / 1000) * this.speed;
      last = now;
      const k = lowerBound(this.times, simT);
      if (k !== this.index) this.seek(k);
      if (k >= this.n - 1) {
        this.pause();
        return;
      }
      this.raf = requestAnimationFrame(step);
    };
    this.raf = requestAnimationFrame(step);
  }

  pause() {
    this.playing = false;
    cancelAnimationFrame(this.raf);
    this.play.textContent = '▶ play';
  }

  destroy() {
    this.pause();
    this.el.remove();
  }
}
