// Browser tests of the dashboard: Debian's Chromium, headless, driven by
// playwright-core (from web/node_modules), against a real `floatarm serve` on
// an ephemeral port with a temporary database. A console error or an uncaught
// page error fails the test. Screenshots go to --artifacts.
//
//   node tests/web/dashboard_test.mjs --floatarm build/bin/floatarm \
//     --web-root web/dist --artifacts build/web-test-artifacts
//
// --base-url URL uses a server that is already running instead.
import { spawn } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync, existsSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';

const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, '..', '..');

function args() {
  const out = {};
  const a = process.argv.slice(2);
  for (let k = 0; k < a.length; k += 2) {
    if (!a[k].startsWith('--')) throw new Error(`unexpected argument ${a[k]}`);
    out[a[k].slice(2)] = a[k + 1];
  }
  return out;
}
const opt = args();
const artifacts = resolve(opt.artifacts || join(tmpdir(), 'floatarm-web-artifacts'));
const webRoot = resolve(opt['web-root'] || join(repo, 'web', 'dist'));
const chromiumPath = opt.chromium || process.env.FLOATARM_CHROMIUM || '/usr/bin/chromium';

const require = createRequire(join(repo, 'web', 'package.json'));
const { chromium } = require('playwright-core');

const CHROMIUM_FLAGS = [
  '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];

let server = null;
let baseUrl = opt['base-url'] || null;
let context = null;
let tmp = null;

function startServer(name = 'floatarm', extra = []) {
  return new Promise((resolvePromise, reject) => {
    const db = join(tmp, `${name}.db`);
    const proc = spawn(opt.floatarm, ['serve', '--db', db, '--port', '0', '--web-root', webRoot, ...extra], {
      stdio: ['ignore', 'pipe', 'pipe'],
    });
    let out = '';
    let err = '';
    const timer = setTimeout(() => reject(new Error(`floatarm serve did not report its port in 30 s\n${out}\n${err}`)), 30000);
    proc.stdout.on('data', (d) => {
      out += d;
      const m = /floatarm: listening on (http:\/\/[^\s]+)/.exec(out);
      if (m) {
        clearTimeout(timer);
        resolvePromise({ proc, url: m[1].replace(/\/$/, '') });
      }
    });
    proc.stderr.on('data', (d) => { err += d; if (err.length > 20000) err = err.slice(-20000); });
    proc.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`floatarm serve exited (${code}) before listening\n${out}\n${err}`));
    });
    proc.on('error', reject);
  });
}

before(async () => {
  mkdirSync(artifacts, { recursive: true });
  tmp = mkdtempSync(join(tmpdir(), 'floatarm-web-'));
  if (!baseUrl) {
    assert.ok(opt.floatarm, '--floatarm PATH is required (or --base-url)');
    assert.ok(existsSync(join(webRoot, 'index.html')), `${webRoot}/index.html is missing: run scripts/build-web.sh`);
    const s = await startServer();
    server = s.proc;
    baseUrl = s.url;
  }
  context = await chromium.launchPersistentContext(join(tmp, 'chromium-profile'), {
    executablePath: chromiumPath,
    headless: true,
    args: CHROMIUM_FLAGS,
    viewport: { width: 1366, height: 800 },
  });
});

async function stopServer(proc) {
  if (!proc || proc.exitCode !== null) return;
  const exited = new Promise((r) => proc.once('exit', r));
  proc.kill('SIGTERM');
  await Promise.race([exited, new Promise((r) => setTimeout(r, 10000))]);
  if (proc.exitCode === null) proc.kill('SIGKILL');
}

after(async () => {
  if (context) await context.close();
  await stopServer(server);
  if (tmp) rmSync(tmp, { recursive: true, force: true });
});

// Runs fn(page) on a fresh page, then keeps a screenshot (also when fn
// failed) and fails on any console error or page error. `allowed` are
// patterns of console errors a test expects (the browser logs a failed
// request, e.g. the 422 of a bad value, as a console error).
// Every API request the page made ("GET /api/v1/jobs/7"), checked against
// the OpenAPI document at the end.
const apiCalls = new Set();

async function withPage(name, hash, allowed, fn, base = null) {
  const page = await context.newPage();
  const problems = [];
  page.on('request', (r) => {
    const u = new URL(r.url());
    if (u.pathname.startsWith('/api/')) apiCalls.add(`${r.method()} ${u.pathname}`);
  });
  page.on('console', (msg) => {
    if (msg.type() !== 'error') return;
    const text = msg.text();
    if (allowed.some((re) => re.test(text))) return;
    problems.push(`console error: ${text}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  try {
    await page.goto(`${base || baseUrl}/${hash}`);
    await fn(page);
  } finally {
    await page.screenshot({ path: join(artifacts, `${name}.png`), fullPage: true }).catch(() => {});
    await page.close();
  }
  assert.deepEqual(problems, [], `errors in the browser console:\n${problems.join('\n')}`);
}

async function api(method, path, body) {
  const res = await fetch(`${baseUrl}/api/v1${path}`, {
    method,
    headers: body === undefined ? {} : { 'Content-Type': 'application/json' },
    body: body === undefined ? undefined : JSON.stringify(body),
  });
  const text = await res.text();
  return { status: res.status, body: text ? JSON.parse(text) : null };
}

describe('dashboard', () => {
  test('run a scenario: the replay and the plots are drawn', async () => {
    await withPage('run', '#/run', [], async (page) => {
      // the paper's defaults
      assert.equal(await page.inputValue('input[name=mass_ratio]'), '3');
      assert.equal(await page.inputValue('input[name=target_x_cm]'), '0');
      assert.equal(await page.inputValue('input[name=target_y_cm]'), '100');
      assert.equal(await page.inputValue('select[name="schedule.type"]'), 'heuristic');
      assert.equal(await page.inputValue('select[name="eoc.mode"]'), 'paper_rule');
      assert.ok(await page.isChecked('input[name="servoing.on"]'));
      await page.click('form.scenario-form button[type=submit]');
      await page.waitForSelector('.run-result[data-rendered]', { timeout: 60000 });
      await page.waitForSelector('#run-status .state-succeeded');
      // replay: the arm, the base, the target, the path and the update instants
      const armPoints = await page.getAttribute('.replay-svg polyline.arm', 'points');
      assert.ok(armPoints && armPoints.split(' ').length >= 3, `arm polyline: ${armPoints}`);
      assert.ok(await page.getAttribute('.replay-svg polygon.base', 'points'));
      assert.equal(await page.locator('.replay-svg .target').count(), 1);
      assert.ok((await page.locator('.scrub-ticks .tick-update').count()) > 0, 'update instants on the scrubber');
      assert.ok((await page.locator('.replay-svg .ghost-arm').count()) > 0, 'arm at the update instants');
      // scrubbing moves the arm and the clock
      const before = await page.textContent('.replay-time');
      const max = Number(await page.getAttribute('.scrubber', 'max'));
      await page.locator('.scrubber').fill(String(Math.round(max / 2)));
      const mid = await page.textContent('.replay-time');
      assert.notEqual(mid, before);
      assert.notEqual(await page.getAttribute('.replay-svg polyline.arm', 'points'), armPoints);
      await page.click('.replay .play');
      await page.waitForTimeout(400);
      await page.click('.replay .play');
      // the time plots, each drawn on a canvas
      for (const name of ['Joint angles', 'Joint velocities', 'Joint torques']) {
        const plot = page.locator(`.plot[data-plot="${name}"] .uplot canvas`);
        assert.equal(await plot.count(), 1, `${name} plot`);
        const box = await plot.boundingBox();
        assert.ok(box.width > 200 && box.height > 100, `${name} size ${JSON.stringify(box)}`);
      }
      assert.equal(await page.locator('.plot[data-plot="errors"] .uplot').count(), 1);
      assert.match(await page.textContent('[data-metric=errors_cm]'), /^\d+(\.\d+)?(:\d+(\.\d+)?)* cm$/);
      await page.locator('.replay-card').screenshot({ path: join(artifacts, 'run-replay.png') });
    });
  });

  test('a bad value shows the server\'s message next to its field', async () => {
    const expected = await api('POST', '/jobs', { model: { paper: { mass_ratio: -1 } } });
    assert.equal(expected.status, 422);
    await withPage('bad-value', '#/run', [/status of 422/], async (page) => {
      await page.fill('input[name=mass_ratio]', '-1');
      await page.click('form.scenario-form button[type=submit]');
      const msg = page.locator('label.field:has(input[name=mass_ratio]) .field-error');
      await msg.waitFor({ timeout: 10000 });
      assert.equal((await msg.textContent()).trim(), expected.body.error);
      assert.equal(await page.getAttribute('input[name=mass_ratio]', 'aria-invalid'), 'true');
      // a second bad value in another field moves the message there
      await page.fill('input[name=mass_ratio]', '3');
      await page.fill('input[name="servoing.max_servos"]', '-1');
      await page.click('form.scenario-form button[type=submit]');
      const msg2 = page.locator('label.field:has(input[name="servoing.max_servos"]) .field-error');
      await msg2.waitFor({ timeout: 10000 });
      assert.equal(await page.locator('label.field:has(input[name=mass_ratio]) .field-error').count(), 0);
    });
  });

  test('sweep and study errors are shown by the fields they name', async () => {
    const sweepError = await api('POST', '/sweeps', { axes: { mass_ratios: [3, -1] } });
    assert.equal(sweepError.status, 422);
    await withPage('sweep-error', '#/sweeps', [/status of 422/], async (page) => {
      await page.fill('input[name=mass_ratios]', '3, -1');
      await page.click('form.sweep-form button[type=submit]');
      const msg = page.locator('label.field:has(input[name=mass_ratios]) .field-error');
      await msg.waitFor({ timeout: 10000 });
      assert.equal((await msg.textContent()).trim(), sweepError.body.error);
      // the same error from a pasted document goes to the form's general box
      await page.fill('input[name=mass_ratios]', '3');
      await page.click('form.sweep-form .document-box summary');
      await page.fill('form.sweep-form textarea[name=document]', JSON.stringify({ axes: { mass_ratios: [3, -1] } }));
      await page.click('form.sweep-form button[type=submit]');
      const box = page.locator('form.sweep-form .form-error');
      await box.waitFor({ state: 'visible', timeout: 10000 });
      assert.match(await box.textContent(), new RegExp(sweepError.body.error.replace(/[[\]().*+?^$|]/g, '\\$&')));
      assert.equal(await page.locator('form.sweep-form .field-error').count(), 0);
    });
    await withPage('study-error', '#/studies', [/status of 422/], async (page) => {
      for (const c of ['k0', 'c0']) await page.uncheck(`input[name="fit.${c}"]`);
      await page.fill('input[name="a0.lower"]', '70');
      await page.fill('input[name="a0.upper"]', '40');
      await page.click('form.study-form button[type=submit]');
      const msg = page.locator('td.field:has(input[name="a0.upper"]) .field-error');
      await msg.waitFor({ timeout: 10000 });
      assert.match(await msg.textContent(), /upper/);
    });
  });

  test('the schedule and study forms are built from the server\'s coefficient tables', async () => {
    const tables = await api('GET', '/coefficients');
    assert.equal(tables.status, 200);
    const { coefficients, algorithms } = tables.body;
    assert.equal(coefficients.length, 9);
    await withPage('coefficient-tables', '#/studies', [], async (page) => {
      const rows = page.locator('form.study-form table.coeff-form tbody tr');
      await rows.first().waitFor();
      assert.deepEqual(await rows.evaluateAll((rs) => rs.map((r) => r.dataset.name)), coefficients.map((c) => c.name));
      for (const c of coefficients) {
        const row = page.locator(`form.study-form table.coeff-form tr[data-name="${c.name}"]`);
        assert.equal(await row.locator('td:nth-child(2)').textContent(), c.symbol);
        assert.equal(Number(await row.locator('td:nth-child(3)').textContent()), c.paper, c.name);
        assert.equal(Number(await page.inputValue(`input[name="${c.name}.lower"]`)), c.lower, c.name);
        assert.equal(Number(await page.inputValue(`input[name="${c.name}.upper"]`)), c.upper, c.name);
        assert.equal(Number(await page.inputValue(`input[name="${c.name}.start"]`)), c.paper, c.name);
      }
      const options = await page.locator('select[name="optimizer.algorithm"] option').evaluateAll((os) => os.map((o) => o.value));
      assert.deepEqual(options, algorithms.map((a) => a.name));
      assert.equal(await page.inputValue('select[name="optimizer.algorithm"]'), tables.body.default_algorithm);

      // Another table from the server gives another form: the page has no copy.
      await page.route('**/api/v1/coefficients', async (route) => {
        const res = await route.fetch();
        const body = await res.json();
        body.coefficients = body.coefficients.slice(0, 8);
        body.coefficients[0].paper = 56;
        body.coefficients[0].lower = 21;
        body.algorithms = body.algorithms.slice(0, 3);
        body.default_algorithm = body.algorithms[2].name;
        await route.fulfill({ response: res, json: body });
      });
      await page.reload();
      await rows.first().waitFor();
      assert.equal(await rows.count(), 8);
      assert.equal(await page.inputValue('input[name="a0.start"]'), '56');
      assert.equal(await page.inputValue('input[name="a0.lower"]'), '21');
      assert.equal(await page.locator('select[name="optimizer.algorithm"] option').count(), 3);
      assert.equal(await page.inputValue('select[name="optimizer.algorithm"]'), algorithms[2].name);
      await page.goto(`${baseUrl}/#/run`);
      await page.locator('input[name="schedule.coefficients.a0"]').waitFor();
      assert.equal(await page.inputValue('input[name="schedule.coefficients.a0"]'), '56');
      assert.equal(await page.locator(`input[name="schedule.coefficients.${coefficients[8].name}"]`).count(), 0);
      await page.unroute('**/api/v1/coefficients');
    });
    // The scenario form's schedule editor: the paper's values, labelled by the paper's symbols.
    await withPage('schedule-coefficients', '#/run', [], async (page) => {
      for (const c of coefficients) {
        assert.equal(Number(await page.inputValue(`input[name="schedule.coefficients.${c.name}"]`)), c.paper, c.name);
      }
      const labels = await page.locator('.sched-params.coeffs label.field .label').allTextContents();
      assert.deepEqual(labels.slice(0, coefficients.length), coefficients.map((c) => c.symbol));
    });
  });

  test('a tiny sweep is drawn as a heatmap per mass ratio', async () => {
    await withPage('sweep', '#/sweeps', [], async (page) => {
      await page.fill('input[name=mass_ratios]', '3, 25');
      await page.fill('input[name=targets_x]', '0, 1');
      await page.fill('input[name=targets_y]', '1, 2');
      await page.fill('input[name="base.movement_time_s"]', '10');
      await page.fill('input[name="base.servoing.max_servos"]', '2');
      await page.click('form.sweep-form button[type=submit]');
      await page.waitForSelector('#sweep-detail[data-state=succeeded]', { timeout: 60000 });
      await page.waitForFunction(() => document.querySelectorAll('table.heatmap .cell.done, table.heatmap .cell.failed').length === 8);
      assert.equal(await page.locator('table.heatmap').count(), 2);
      assert.deepEqual(await page.locator('table.heatmap').evaluateAll((ts) => ts.map((t) => t.dataset.massRatio)), ['3', '25']);
      const texts = await page.locator('table.heatmap .cell.done .errs').allTextContents();
      assert.ok(texts.length > 0);
      for (const t of texts) assert.match(t, /^\d+(\.\d+)?(:\d+(\.\d+)?)*$/);
      // the list shows its progress
      await page.waitForSelector('.sweeps-list .progress-text');
      // filter by mass ratio: one table left
      await page.selectOption('select[name=mass_ratio]', '25');
      await page.waitForFunction(() => document.querySelectorAll('table.heatmap').length === 1);
      assert.equal(await page.getAttribute('table.heatmap', 'data-mass-ratio'), '25');
      // the CSV link is the API's
      const href = await page.getAttribute('a.csv', 'href');
      assert.match(href, /format=csv/);
      const csv = await fetch(new URL(href, baseUrl));
      assert.equal(csv.status, 200);
      const header = (await csv.text()).split('\n')[0].split(',');
      for (const c of ['index', 'mass_ratio', 'target_x_m', 'target_y_m', 'errors_cm']) assert.ok(header.includes(c), `CSV header ${header}`);
      await page.selectOption('select[name=mass_ratio]', '');
      await page.waitForFunction(() => document.querySelectorAll('table.heatmap').length === 2);
    });
  });

  test('a sweep with a field axis has a heatmap per mass ratio and field value', async () => {
    const created = await api('POST', '/sweeps', {
      base: { movement_time_s: 5, servoing: { max_servos: 0 } },
      axes: { mass_ratios: [3, 25], targets: [[0, 1], [1, 1]], fields: [{ path: 'controller.omega_n', values: [8, 12] }] },
    });
    assert.equal(created.status, 202, JSON.stringify(created.body));
    await withPage('sweep-fields', `#/sweeps/${created.body.id}`, [], async (page) => {
      await page.waitForSelector('#sweep-detail[data-state=succeeded]', { timeout: 30000 });
      await page.waitForFunction(() => document.querySelectorAll('table.heatmap .cell.done, table.heatmap .cell.failed').length === 8);
      const tables = await page.locator('table.heatmap').evaluateAll((ts) => ts.map((t) => [t.dataset.massRatio, t.dataset.fields, t.caption.textContent]));
      assert.deepEqual(tables, [
        ['3', '{"controller.omega_n":8}', 'R_M = 3 · controller.omega_n = 8'],
        ['3', '{"controller.omega_n":12}', 'R_M = 3 · controller.omega_n = 12'],
        ['25', '{"controller.omega_n":8}', 'R_M = 25 · controller.omega_n = 8'],
        ['25', '{"controller.omega_n":12}', 'R_M = 25 · controller.omega_n = 12'],
      ]);
      // one point per cell: the field values are no longer stacked
      assert.equal(await page.locator('table.heatmap td.cell-multi:has(.cell + .cell)').count(), 0);
    });
  });

  test('a tiny study shows its convergence, its coefficients and Figs. 14-16', async () => {
    await withPage('study', '#/studies', [], async (page) => {
      await page.fill('input[name="training.mass_ratios"]', '3');
      await page.fill('input[name="training.x_m"]', '1, -1');
      await page.fill('input[name="training.y_m"]', '1, 2');
      await page.fill('input[name="validation.mass_ratios"]', '3');
      await page.fill('input[name="validation.x_m"]', '0.5');
      await page.fill('input[name="validation.y_m"]', '1.5');
      await page.fill('input[name=movement_time_s]', '5');
      await page.fill('input[name=max_servos]', '0');
      for (const c of ['k0', 'c0']) await page.uncheck(`input[name="fit.${c}"]`);
      await page.fill('input[name="a0.lower"]', '40');
      await page.fill('input[name="a0.upper"]', '70');
      await page.fill('input[name="optimizer.maxeval"]', '6');
      await page.click('form.study-form button[type=submit]');
      await page.waitForSelector('#study-detail .state-succeeded', { timeout: 90000 });
      await page.waitForSelector('[data-plot=convergence] .uplot canvas');
      await page.waitForFunction(() => document.querySelector('[data-plot=convergence]').dataset.evaluations === '6');
      const names = await page.locator('#coefficient-table tbody tr').evaluateAll((rs) => rs.map((r) => r.dataset.name));
      assert.deepEqual(names, ['a0', 'a1']);
      const paperA0 = await page.textContent('#coefficient-table tr[data-name=a0] td:nth-child(2)');
      assert.equal(paperA0, '55');
      const fitted = await page.textContent('#coefficient-table tr[data-name=a0] td:nth-child(6)');
      assert.ok(Number.isFinite(Number(fitted)), `fitted a0: ${fitted}`);
      await page.waitForFunction(() => document.querySelectorAll('.figs .uplot').length === 3);
      // Fig. 16 as the paper draws it: S_u against the reference k, eq 46's
      // curve and the shifted instants, for the paper's and the fitted coefficients
      // (redrawn with the fitted coefficients once the study finished)
      await page.waitForFunction(() => [...document.querySelectorAll('[data-plot=fig16] .u-legend .u-label')].some((l) => l.textContent.startsWith('fitted')));
      const fig16 = page.locator('[data-plot=fig16]');
      assert.equal(await fig16.getAttribute('data-x-axis'), 'reference k (% of T)');
      const h16 = await api('POST', '/heuristics', { points: [{ mass_ratio: 3, delta_e_percent: 100 }] });
      const p16 = h16.body.points[0];
      assert.ok(p16.reference_k_percent.length > 1 && p16.times_percent.length === p16.reference_k_percent.length, JSON.stringify(p16));
      assert.ok(Number(await fig16.getAttribute('data-points')) >= p16.reference_k_percent.length);
      assert.deepEqual(await fig16.locator('.u-legend .u-series:not(:first-child) .u-label').allTextContents(),
        ['paper: eq 46 (unshifted)', 'paper: S_u (shifted)', 'fitted: eq 46 (unshifted)', 'fitted: S_u (shifted)']);
      await page.locator('.figs').screenshot({ path: join(artifacts, 'study-figs.png') });
      // instants not one per reference k: against the update number, with a note
      await page.route('**/api/v1/heuristics', async (route) => {
        const res = await route.fetch();
        const body = await res.json();
        for (const p of body.points) p.times_percent = p.times_percent.slice(1);
        await route.fulfill({ response: res, json: body });
      });
      await page.click('.fig16-controls button');
      await page.waitForSelector('[data-plot=fig16][data-x-axis="update k"]');
      assert.ok(Number(await page.getAttribute('[data-plot=fig16]', 'data-points')) >= p16.times_percent.length - 1);
      assert.deepEqual(await fig16.locator('.u-legend .u-series:not(:first-child) .u-label').allTextContents(), ['paper', 'fitted']);
      assert.match(await page.textContent('.figs .fig-note'), /update number/);
      await page.unroute('**/api/v1/heuristics');
      await page.waitForSelector('#objective-table');
      await page.check('input[name=log_scale]');
      await page.waitForSelector('[data-plot=convergence] .uplot canvas');
    });
  });

  // a study that would run for an hour: a global search with no tolerance
  // (maxeval x 6 training points within the server's 100 000 points)
  const longStudy = {
    training: { base: {}, axes: { targets: { x_m: [-1, 0, 1], y_m: [1, 2], z_m: 0 } } },
    coefficients: { a0: {}, a1: {} },
    optimizer: { algorithm: 'DIRECT_L', maxeval: 10000, xtol_rel: 0, ftol_rel: 0 },
  };

  test('a running study stops with its stop button, keeping the best so far', async () => {
    const created = await api('POST', '/studies', longStudy);
    assert.equal(created.status, 202, JSON.stringify(created.body));
    await withPage('study-stop', `#/studies/${created.body.id}`, [], async (page) => {
      await page.waitForFunction(() => Number((document.querySelector('[data-plot=convergence]') || {}).dataset?.evaluations || 0) >= 2, null, { timeout: 30000 });
      await page.click('#study-detail button[name=stop]');
      await page.waitForSelector('#study-detail .state-cancelled', { timeout: 30000 });
      assert.ok(Number.isFinite(Number(await page.textContent('#coefficient-table tr[data-name=a0] td:nth-child(6)'))));
    });
  });

  test('the queue lists work by state and cancels it', async () => {
    const created = await api('POST', '/studies', longStudy);
    assert.equal(created.status, 202, JSON.stringify(created.body));
    await withPage('queue', '#/queue', [], async (page) => {
      const row = page.locator(`.queue-section[data-kind=studies] tr[data-id="${created.body.id}"]`);
      await row.waitFor({ timeout: 20000 });
      await row.locator('button[data-action=cancel]').click();
      await page.locator('.queue-section[data-kind=studies] button.chip[data-state=cancelled]').click();
      await page.locator(`.queue-section[data-kind=studies] tr[data-id="${created.body.id}"][data-state=cancelled]`).waitFor({ timeout: 30000 });
      const st = await api('GET', `/studies/${created.body.id}`);
      assert.equal(st.body.state, 'cancelled');
    });
  });

  test('with a token configured, POSTs need it: the page says so, then sends it', async (t) => {
    if (!opt.floatarm) return t.skip('needs --floatarm');
    const guarded = await startServer('guarded', ['--token', 'web-test-token']);
    try {
      await withPage('token', '#/run', [/status of 401/], async (page) => {
        await page.fill('input[name=movement_time_s]', '5');
        await page.click('form.scenario-form button[type=submit]');
        const box = page.locator('form.scenario-form .form-error');
        await box.waitFor({ state: 'visible', timeout: 10000 });
        assert.match(await box.textContent(), /401/);
        await page.fill('#token-input', 'web-test-token');
        await page.press('#token-input', 'Enter');
        await page.click('form.scenario-form button[type=submit]');
        await page.waitForSelector('.run-result[data-rendered]', { timeout: 60000 });
      }, guarded.url);
    } finally {
      await stopServer(guarded.proc);
    }
  });

  test('every request the page made is in the OpenAPI document', async () => {
    const doc = await api('GET', '/openapi.json');
    assert.equal(doc.status, 200);
    const routes = Object.entries(doc.body.paths).map(([path, ops]) => ({
      re: new RegExp(`^${path.replace(/\{[^}]+\}/g, '[^/]+')}$`),
      methods: Object.keys(ops).map((m) => m.toUpperCase()),
    }));
    assert.ok(apiCalls.size > 10, [...apiCalls].join(', '));
    for (const call of apiCalls) {
      const [method, path] = call.split(' ');
      assert.ok(routes.some((r) => r.re.test(path) && r.methods.includes(method)), `${call} is not in openapi.json`);
    }
  });
});
