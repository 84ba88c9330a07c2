// View 1: run one scenario (POST /jobs), watch its state, then the replay and
// the time plots of the paper's Figs. 7–12, 17, 18.
import { get, post } from './api.js';
import {
  h, put, fmt, field, numberInput, select, num, clearErrors, showError, stateBadge, FINISHED, poller,
} from './dom.js';
import { scheduleEditor } from './schedule.js';
import { plot, destroy, PALETTE } from './plots.js';
import { Replay } from './replay.js';

const DEG = 180 / Math.PI;

function buildForm(tables, onSubmit) {
  const i = {
    massRatio: numberInput('mass_ratio', 3, 'model.paper.mass_ratio model'),
    targetX: numberInput('target_x_cm', 0, 'target_m[0] target_m'),
    targetY: numberInput('target_y_cm', 100, 'target_m[1]'),
    movementTime: numberInput('movement_time_s', 30, 'movement_time_s'),
    estimate: numberInput('mass_ratio_estimate', 0, 'mass_ratio_estimate'),
    eocMode: select('eoc.mode', [
      ['paper_rule', 'paper rule (§10)'], ['always', 'always'], ['off', 'off'],
    ], 'paper_rule', 'eoc.mode eoc'),
    eocGain: numberInput('eoc.gain', 1, 'eoc.gain'),
    eocThreshold: numberInput('eoc.threshold_fraction', 0.25, 'eoc.threshold_fraction'),
    servo: h('input', { type: 'checkbox', name: 'servoing.on', checked: true, 'data-field': 'servoing' }),
    maxServos: numberInput('servoing.max_servos', 5, 'servoing.max_servos'),
    servoTime: numberInput('servoing.movement_time_s', 6, 'servoing.movement_time_s'),
    tolerance: numberInput('servoing.tolerance_cm', 1, 'servoing.tolerance_m'),
    omega: numberInput('controller.omega_n', 10, 'controller.omega_n controller'),
    zeta: numberInput('controller.zeta', 1, 'controller.zeta'),
    sample: numberInput('record.sample_period_s', 0.1, 'record.sample_period_s record'),
  };
  const schedule = scheduleEditor(tables, 'schedule');
  const servoParams = h('div', { class: 'row' },
    field('max servos', i.maxServos, 'count'),
    field('servo time', i.servoTime, 's'),
    field('tolerance', i.tolerance, 'cm'));
  i.servo.addEventListener('change', () => { servoParams.hidden = !i.servo.checked; });

  const form = h('form', { class: 'card scenario-form', novalidate: true, autocomplete: 'off' },
    h('h2', {}, 'Scenario'),
    h('fieldset', {}, h('legend', {}, 'System and target'),
      field('mass ratio R_M', i.massRatio, 'M_B / Σm', 'base mass over arm mass (the paper system)'),
      h('div', { class: 'row' }, field('target x', i.targetX, 'cm'), field('target y', i.targetY, 'cm')),
      field('movement time', i.movementTime, 's')),
    h('fieldset', {}, h('legend', {}, 'Updates'), schedule.el,
      field('R_M told to the heuristic', i.estimate, '0 = true', 'mass_ratio_estimate: 0 uses the model\'s own')),
    h('fieldset', {}, h('legend', {}, 'Endpoint overcompensation'),
      field('EOC', i.eocMode),
      h('div', { class: 'row' }, field('gain g', i.eocGain, '–'), field('threshold', i.eocThreshold, '× arm length'))),
    h('fieldset', {}, h('legend', {}, 'Endpoint servoing'),
      h('label', { class: 'field check' }, i.servo, h('span', {}, 'servo to the target after the first movement')),
      servoParams),
    h('details', { class: 'advanced' }, h('summary', {}, 'Controller and recording'),
      h('div', { class: 'row' }, field('ω_n', i.omega, 'rad/s'), field('ζ', i.zeta, '–')),
      field('sample period', i.sample, 's')),
    h('div', { class: 'form-error', role: 'alert', hidden: true }),
    h('div', { class: 'actions' },
      h('button', { type: 'submit', class: 'primary', name: 'submit' }, 'Run scenario'),
      h('button', { type: 'button', class: 'link', onclick: () => reset() }, 'paper defaults')));

  function cm(input) {
    const v = num(input);
    return typeof v === 'number' ? v / 100 : v;
  }

  function read() {
    const spec = {
      model: { paper: { mass_ratio: num(i.massRatio) } },
      target_m: [cm(i.targetX), cm(i.targetY)],
      movement_time_s: num(i.movementTime),
      schedule: schedule.read(),
      mass_ratio_estimate: num(i.estimate),
      eoc: { mode: i.eocMode.value, gain: num(i.eocGain), threshold_fraction: num(i.eocThreshold) },
      servoing: i.servo.checked
        ? { max_servos: num(i.maxServos), movement_time_s: num(i.servoTime), tolerance_m: cm(i.tolerance) }
        : { max_servos: 0 },
      controller: { omega_n: num(i.omega), zeta: num(i.zeta) },
      record: { sample_period_s: num(i.sample) },
    };
    return JSON.parse(JSON.stringify(spec)); // drops undefined (empty inputs take the defaults)
  }

  const defaults = new Map();
  for (const el of form.querySelectorAll('input, select')) defaults.set(el, el.type === 'checkbox' ? el.checked : el.value);
  function reset() {
    for (const [el, v] of defaults) {
      if (el.type === 'checkbox') el.checked = v;
      else el.value = v;
      el.dispatchEvent(new Event('change'));
    }
    clearErrors(form);
  }

  // Fill from a stored job's scenario (the spec with every default written out).
  function set(sc) {
    if (!sc) return;
    let mr = sc.model && sc.model.paper && sc.model.paper.mass_ratio;
    if (mr === undefined && sc.model && sc.model.base && Array.isArray(sc.model.links)) {
      // the model written out: R_M = M_B / Σ m_link
      const arm = sc.model.links.reduce((a, l) => a + ((l.body && l.body.mass_kg) || 0), 0);
      const base = sc.model.base.body && sc.model.base.body.mass_kg;
      if (arm > 0 && base) mr = +(base / arm).toPrecision(12);
    }
    if (mr !== undefined) i.massRatio.value = mr;
    if (Array.isArray(sc.target_m)) {
      i.targetX.value = +(sc.target_m[0] * 100).toPrecision(12);
      i.targetY.value = +(sc.target_m[1] * 100).toPrecision(12);
    }
    if (sc.movement_time_s !== undefined) i.movementTime.value = sc.movement_time_s;
    if (sc.schedule) schedule.set(sc.schedule);
    if (sc.mass_ratio_estimate !== undefined) i.estimate.value = sc.mass_ratio_estimate;
    if (sc.eoc) {
      if (sc.eoc.mode) i.eocMode.value = sc.eoc.mode;
      if (sc.eoc.gain !== undefined) i.eocGain.value = sc.eoc.gain;
      if (sc.eoc.threshold_fraction !== undefined) i.eocThreshold.value = sc.eoc.threshold_fraction;
    }
    if (sc.servoing) {
      const n = sc.servoing.max_servos;
      i.servo.checked = n === undefined || n > 0;
      if (n > 0) i.maxServos.value = n;
      if (sc.servoing.movement_time_s !== undefined) i.servoTime.value = sc.servoing.movement_time_s;
      if (sc.servoing.tolerance_m !== undefined) i.tolerance.value = +(sc.servoing.tolerance_m * 100).toPrecision(12);
      i.servo.dispatchEvent(new Event('change'));
    }
    if (sc.controller) {
      if (sc.controller.omega_n !== undefined) i.omega.value = sc.controller.omega_n;
      if (sc.controller.zeta !== undefined) i.zeta.value = sc.controller.zeta;
    }
    if (sc.record && sc.record.sample_period_s !== undefined) i.sample.value = sc.record.sample_period_s;
  }

  form.addEventListener('submit', (ev) => {
    ev.preventDefault();
    clearErrors(form);
    onSubmit(read());
  });
  return { form, set };
}

function errorsText(errorsCm) {
  return (errorsCm || []).map((e) => (e >= 1 ? Math.round(e) : e >= 0.01 ? Number(e.toPrecision(1)) : 0)).join(':');
}

// Columns of the trajectory by joint: {i, q_desired, q, v_desired, v, torque, angular}
function jointColumns(columns) {
  const joints = new Map();
  columns.forEach((c, k) => {
    const m = /^joint(\d+)_(q_desired|q|v_desired|v|torque)_/.exec(c);
    if (!m) return;
    const j = Number(m[1]);
    if (!joints.has(j)) joints.set(j, { i: j });
    joints.get(j)[m[2]] = k;
    if (m[2] === 'q') joints.get(j).angular = c.endsWith('_rad');
  });
  return [...joints.values()].sort((a, b) => a.i - b.i);
}

// tables: coefficientTables(), for the schedule editor.
export function createRunView(root, tables) {
  let current = null; // {jobId, poll, replay, plots}
  const result = h('div', { class: 'run-result' });
  const status = h('div', { class: 'card status', id: 'run-status' }, h('p', { class: 'muted' },
    'Set the scenario (the paper\'s defaults are filled in) and run it. The replay and the plots appear when the job has succeeded.'));
  const { form, set } = buildForm(tables, submit);
  root.append(h('div', { class: 'run-layout' }, h('div', { class: 'run-side' }, form), h('div', { class: 'run-main' }, status, result)));

  function teardown() {
    if (!current) return;
    if (current.poll) current.poll.stop();
    if (current.replay) current.replay.destroy();
    for (const p of current.plots || []) destroy(p);
    current = null;
    put(result);
  }

  async function submit(spec) {
    const btn = form.querySelector('button[type=submit]');
    btn.disabled = true;
    try {
      const r = await post('/jobs', spec);
      location.hash = `#/run/${r.id}`;
    } catch (e) {
      showError(form, e);
    } finally {
      btn.disabled = false;
    }
  }

  function showStatus(job) {
    const s = job.summary;
    const cancel = !FINISHED.has(job.state)
      ? h('button', { type: 'button', class: 'danger small', onclick: async () => {
        try { await post(`/jobs/${job.id}/cancel`); } catch (e) { status.append(h('div', { class: 'form-error' }, e.message)); }
      } }, 'cancel')
      : null;
    put(status, 
      h('div', { class: 'status-line' }, h('strong', {}, `Job ${job.id}`), stateBadge(job.state), cancel,
        h('span', { class: 'muted' }, `created ${new Date(job.created_at).toLocaleTimeString(undefined, { hour12: false })}`)),
      job.error ? h('div', { class: 'form-error' }, (job.error.field ? `${job.error.field}: ` : '') + job.error.error) : null,
      s ? h('dl', { class: 'metrics' },
        h('dt', {}, 'termination'), h('dd', { 'data-metric': 'termination' }, s.termination),
        h('dt', {}, 'final error'), h('dd', { 'data-metric': 'final_error' }, `${fmt(s.final_error_m * 100)} cm`),
        h('dt', {}, 'error after each movement'), h('dd', { 'data-metric': 'errors_cm' },
          job.result && (job.result.errors_cm || []).length ? `${errorsText(job.result.errors_cm)} cm` : '–'),
        h('dt', {}, 'servos'), h('dd', {}, s.servos),
        h('dt', {}, 'updates NUM_u'), h('dd', {}, s.num_updates),
        h('dt', {}, 'energy EN_j'), h('dd', {}, `${fmt(s.energy_J)} J`),
        job.result && job.result.base ? [
          h('dt', {}, 'base moved DIST_b'), h('dd', {}, `${fmt(job.result.base.final_displacement_m)} m, ${fmt(job.result.base.final_rotation_rad * DEG)}°`),
        ] : null) : null);
  }

  async function load(jobId) {
    teardown();
    current = { jobId, plots: [] };
    const me = current;
    put(status, h('p', { class: 'muted' }, `Job ${jobId}: loading…`));
    let filled = false;
    me.poll = poller(async () => {
      const job = await get(`/jobs/${jobId}`);
      if (current !== me) return false;
      if (!filled && job.scenario) {
        set(job.scenario);
        filled = true;
      }
      showStatus(job);
      if (job.error && job.error.field) showError(form, { message: job.error.error, field: job.error.field });
      if (!FINISHED.has(job.state)) return true;
      if (job.state === 'succeeded') {
        const traj = await get(`/jobs/${jobId}/trajectory`);
        if (current !== me) return false;
        render(me, job, traj);
      }
      return false;
    }, 400, (e) => {
      put(status, h('div', { class: 'form-error' }, `Job ${jobId}: ${e.message}`));
      if (current === me && me.poll) me.poll.stop();
    });
  }

  function render(me, job, traj) {
    const cols = traj.columns;
    const t = traj.rows.map((r) => r[cols.indexOf('time_s')]);
    const movements = traj.movements || (job.result && job.result.movements) || [];
    // the replay's time is drawn on the time plots as a dark line
    let cursorT = null;
    const timePlots = [];
    const fixedMarkers = [
      ...movements.map((m) => ({ x: m.start_time_s, color: 'rgba(60,60,60,0.5)', dash: [4, 3] })),
      ...movements.flatMap((m) => (m.update_times_s || []).map((x) => ({ x, color: 'rgba(200,40,40,0.45)' }))),
    ];
    const markers = () => (cursorT === null ? fixedMarkers : [...fixedMarkers, { x: cursorT, color: '#1d2a3a', width: 1.5 }]);
    let pending = false;
    const onTime = (t) => {
      cursorT = t;
      if (pending) return;
      pending = true;
      requestAnimationFrame(() => {
        pending = false;
        for (const u of timePlots) u.redraw(false, false);
      });
    };

    const replayBox = h('div', { class: 'card replay-card' }, h('h3', {}, 'Replay in the inertial plane'));
    const plotsBox = h('div', { class: 'card plots-card' },
      h('h3', {}, 'Joints against time'),
      h('p', { class: 'muted small' }, 'Red lines: update instants; dashed grey: movement starts; dark line: the replay\'s time. Desired dashed, actual solid.'));
    const errBox = h('div', { class: 'card errors-card' }, h('h3', {}, 'Error after each movement'));
    put(result, replayBox, plotsBox, errBox);

    me.replay = new Replay(replayBox, traj, { onTime });
    if (traj.stored_samples !== undefined && traj.recorded_samples !== undefined && traj.stored_samples < traj.recorded_samples) {
      replayBox.append(h('p', { class: 'muted small' }, `${traj.stored_samples} of ${traj.recorded_samples} samples stored (decimated).`));
    }

    const joints = jointColumns(cols);
    const col = (k) => traj.rows.map((r) => r[k]);
    const scale = (arr, f) => arr.map((v) => (v === null ? null : v * f));
    const mk = (title, yLabel, build) => {
      const box = h('div', { class: 'plot', 'data-plot': title });
      plotsBox.append(box);
      const { series, data } = build();
      const u = plot(box, { title, xLabel: 'time (s)', yLabel, series, data: [t, ...data], markers, sync: 'run', height: 200 });
      me.plots.push(u);
      timePlots.push(u);
    };
    const angular = joints.every((j) => j.angular);
    mk('Joint angles', angular ? 'angle (°)' : 'position (rad, m)', () => {
      const series = [];
      const data = [];
      joints.forEach((j, n) => {
        const f = j.angular ? DEG : 1;
        series.push({ label: `θ${j.i + 1} desired`, color: PALETTE[n], dash: [6, 4] });
        data.push(scale(col(j.q_desired), f));
        series.push({ label: `θ${j.i + 1}`, color: PALETTE[n] });
        data.push(scale(col(j.q), f));
      });
      return { series, data };
    });
    mk('Joint velocities', angular ? 'velocity (°/s)' : 'velocity (rad/s, m/s)', () => {
      const series = [];
      const data = [];
      joints.forEach((j, n) => {
        const f = j.angular ? DEG : 1;
        if (j.v_desired !== undefined) {
          series.push({ label: `θ̇${j.i + 1} desired`, color: PALETTE[n], dash: [6, 4] });
          data.push(scale(col(j.v_desired), f));
        }
        series.push({ label: `θ̇${j.i + 1}`, color: PALETTE[n] });
        data.push(scale(col(j.v), f));
      });
      return { series, data };
    });
    mk('Joint torques', angular ? 'torque (N·m)' : 'torque, force (N·m, N)', () => ({
      series: joints.map((j, n) => ({ label: `τ${j.i + 1}`, color: PALETTE[n] })),
      data: joints.map((j) => col(j.torque)),
    }));
    const tg = traj.target_m;
    mk('End-effector distance to the target', 'error (cm)', () => ({
      series: [{ label: 'error', color: PALETTE[3] }],
      data: [traj.chain_m.map((c) => {
        const e = c && c.length ? c[c.length - 1] : null;
        if (!e || e[0] === null || e[1] === null) return null;
        return 100 * Math.hypot(e[0] - tg[0], e[1] - tg[1], (e[2] || 0) - (tg[2] || 0));
      })],
    }));

    // Error after each movement (ACC_e): log-scale points plus a table.
    const done = movements.filter((m) => m.error_m !== null && m.error_m !== undefined);
    const eBox = h('div', { class: 'plot', 'data-plot': 'errors' });
    errBox.append(eBox);
    if (done.length > 0) {
      me.plots.push(plot(eBox, {
        title: 'ACC_e after each movement', xLabel: 'movement', yLabel: 'error (cm)', yLog: true,
        series: [{ label: 'error (cm)', color: PALETTE[1], points: true, line: true, pointSize: 8 }], xIntegers: true,
        data: [done.map((m) => m.index + 1), done.map((m) => Math.max(1e-3, m.error_m * 100))],
        height: 180,
      }));
    }
    const resMov = (job.result && job.result.movements) || movements;
    errBox.append(h('table', { class: 'data movements' },
      h('thead', {}, h('tr', {}, ...['movement', 'kind', 'start (s)', 'duration (s)', 'Δe (%)', 'EOC', 'updates', 'error (cm)'].map((x) => h('th', {}, x)))),
      h('tbody', {}, ...resMov.map((m) => h('tr', {},
        h('td', {}, m.index + 1),
        h('td', {}, m.servo === undefined ? '' : (m.servo ? 'servo' : 'first')),
        h('td', {}, fmt(m.start_time_s)),
        h('td', {}, fmt(m.duration_s)),
        h('td', {}, fmt(m.delta_e_percent)),
        h('td', {}, m.eoc === undefined ? '' : (m.eoc ? 'on' : 'off')),
        h('td', {}, m.num_updates ?? (m.update_times_s || []).length),
        h('td', {}, m.error_m === null || m.error_m === undefined ? '–' : fmt(m.error_m * 100)))))));
    result.dataset.rendered = String(job.id);
  }

  return {
    enter(params) {
      const id = params[0];
      if (id && (!current || String(current.jobId) !== id)) load(id);
    },
    leave() {
      if (current && current.replay) current.replay.pause();
    },
  };
}
