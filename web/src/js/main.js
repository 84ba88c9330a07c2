// The dashboard: four views on the server's HTTP API, chosen by the URL hash
// (#/run[/job], #/sweeps[/id], #/studies[/id], #/queue).
import { get, token, setToken } from './api.js';
import { coefficientTables } from './coefficients.js';
import { h } from './dom.js';
import { createRunView } from './run.js';
import { createSweepsView } from './sweeps.js';
import { createStudiesView } from './studies.js';
import { createQueueView } from './queue.js';

const factories = {
  run: createRunView,
  sweeps: createSweepsView,
  studies: createStudiesView,
  queue: createQueueView,
};
const views = {};
let active = null;
let tables = null; // the server's coefficient tables, which the forms are built from

function route() {
  if (!tables) return; // start() routes once they are in
  const parts = location.hash.replace(/^#\/?/, '').split('/').filter(Boolean);
  const name = factories[parts[0]] ? parts[0] : 'run';
  const params = parts.slice(1);
  if (!views[name]) views[name] = factories[name](document.getElementById(`view-${name}`), tables);
  if (active && active !== name) views[active].leave();
  for (const n of Object.keys(factories)) document.getElementById(`view-${n}`).hidden = n !== name;
  for (const a of document.querySelectorAll('nav.tabs a')) {
    a.classList.toggle('active', a.dataset.tab === name);
    if (a.dataset.tab === name) a.setAttribute('aria-current', 'page');
    else a.removeAttribute('aria-current');
  }
  active = name;
  views[name].enter(params);
}

function tokenBox() {
  const input = document.getElementById('token-input');
  input.value = token();
  const save = () => setToken(input.value.trim());
  input.addEventListener('change', save);
  document.getElementById('token-form').addEventListener('submit', (e) => {
    e.preventDefault();
    save();
  });
}

async function healthBadge() {
  const el = document.getElementById('server-status');
  try {
    const hl = await get('/health');
    el.textContent = `server ${hl.status}${hl.queue ? ` · ${hl.queue.queued} queued · ${hl.queue.running} running` : ''}`;
    el.className = 'server-status ok';
  } catch (e) {
    el.textContent = 'server unreachable';
    el.title = e.message;
    el.className = 'server-status bad';
  }
  setTimeout(healthBadge, 5000);
}

// The views are built once the coefficient tables are read; until then (the
// server unreachable) a note says so and the read is tried again.
async function start() {
  try {
    tables = await coefficientTables();
  } catch (e) {
    let note = document.getElementById('start-error');
    if (!note) {
      note = h('div', { class: 'card form-error', id: 'start-error', role: 'alert' });
      document.querySelector('main').prepend(note);
    }
    note.textContent = `The server's coefficient tables could not be read (${e.message}); trying again…`;
    setTimeout(start, 2000);
    return;
  }
  document.getElementById('start-error')?.remove();
  route();
}

tokenBox();
window.addEventListener('hashchange', route);
start();
healthBadge();
