// Small DOM helpers: element builder, number formatting, field errors.

export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'class') el.className = v;
    else if (k === 'dataset') Object.assign(el.dataset, v);
    else if (k.startsWith('on') && typeof v === 'function') el.addEventListener(k.slice(2), v);
    else if (k === 'text') el.textContent = v;
    else if (v === true) el.setAttribute(k, '');
    else el.setAttribute(k, v);
  }
  for (const c of children.flat()) {
    if (c === undefined || c === null || c === false) continue;
    el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return el;
}

// replaceChildren without the null and false children (which it would print).
export function put(el, ...children) {
  el.replaceChildren(...children.flat().filter((c) => c !== null && c !== undefined && c !== false));
  return el;
}

export function fmt(x, digits = 3) {
  if (x === null || x === undefined || Number.isNaN(x)) return '–';
  if (!Number.isFinite(x)) return x > 0 ? '∞' : '−∞';
  if (x !== 0 && (Math.abs(x) >= 1e5 || Math.abs(x) < 1e-3)) return x.toExponential(digits - 1);
  return Number(x.toPrecision(digits)).toString();
}

export function fmtTime(iso) {
  if (!iso) return '–';
  const d = new Date(iso);
  if (Number.isNaN(d.getTime())) return iso;
  return d.toLocaleString(undefined, { hour12: false });
}

export function stateBadge(state) {
  return h('span', { class: `badge state-${state}`, 'data-state': state }, state);
}

export const FINISHED = new Set(['succeeded', 'failed', 'cancelled']);

// A list of numbers typed as "3, 5, 10" (or spaces). Empty → null.
export function parseList(text) {
  const parts = String(text).split(/[\s,;]+/).filter((s) => s !== '');
  if (parts.length === 0) return null;
  return parts.map((s) => (/^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/.test(s) ? Number(s) : s));
}

// A number input's value: a number, or undefined when empty, or the raw text
// when it is not a number (the server then names the field).
export function num(input) {
  const v = input.value.trim();
  if (v === '') return undefined;
  const n = Number(v);
  return Number.isFinite(n) ? n : v;
}

// Field errors. Inputs carry data-field="<codec path>" (e.g.
// model.paper.mass_ratio, target_m[1], axes.mass_ratios). An error's field is
// shown next to the input with the same path, or else the input whose path is
// the longest prefix of it (target_m[1] → target_m, schedule.coefficients.a0 →
// schedule); otherwise in the form's general error box.
export function clearErrors(form) {
  for (const el of form.querySelectorAll('.field-error')) el.remove();
  for (const el of form.querySelectorAll('[aria-invalid]')) el.removeAttribute('aria-invalid');
  const box = form.querySelector('.form-error');
  if (box) {
    box.textContent = '';
    box.hidden = true;
  }
}

function isPrefixPath(prefix, path) {
  return path === prefix || path.startsWith(`${prefix}.`) || path.startsWith(`${prefix}[`);
}

// general: always in the general box (the error is about a pasted document,
// not the form's fields).
export function showError(form, err, { general = false } = {}) {
  clearErrors(form);
  const field = err.field;
  let best = null;
  let bestLen = -1;
  if (field && !general) {
    for (const el of form.querySelectorAll('[data-field]')) {
      if (el.closest('[hidden]')) continue;
      for (const p of el.dataset.field.split(/\s+/)) {
        if (isPrefixPath(p, field) && p.length > bestLen) {
          best = el;
          bestLen = p.length;
        }
      }
    }
  }
  if (best) {
    best.setAttribute('aria-invalid', 'true');
    const msg = h('div', { class: 'field-error', role: 'alert', 'data-for': field }, err.message);
    const wrap = best.closest('.field') || best.parentElement;
    wrap.append(msg);
    best.focus({ preventScroll: true });
    msg.scrollIntoView({ block: 'nearest' });
    return;
  }
  const box = form.querySelector('.form-error');
  const hint = err.status === 401 ? ' Enter the server\'s token at the top right.' : '';
  const text = (field && !err.message.startsWith(field) ? `${field}: ` : '') + err.message + (err.status ? ` (HTTP ${err.status})` : '') + hint;
  if (box) {
    box.textContent = text;
    box.hidden = false;
  } else {
    alert(text);
  }
}

// A labelled input: label text, the input, its unit, an optional hint.
export function field(label, input, unit, hint) {
  return h(
    'label',
    { class: 'field', title: hint || null },
    h('span', { class: 'label' }, label),
    h('span', { class: 'control' }, input, unit ? h('span', { class: 'unit' }, unit) : null),
  );
}

export function numberInput(name, value, fieldPath, extra = {}) {
  return h('input', {
    type: 'text',
    inputmode: 'decimal',
    name,
    value: value === undefined || value === null ? '' : String(value),
    'data-field': fieldPath,
    size: 7,
    ...extra,
  });
}

export function select(name, options, value, fieldPath) {
  const s = h('select', { name, 'data-field': fieldPath });
  for (const o of options) {
    const [v, label] = Array.isArray(o) ? o : [o, o];
    s.append(h('option', { value: v, selected: v === value }, label));
  }
  return s;
}

// Poller: calls fn every `ms` (a number or a function giving it) until stop(); one call at a time; stops by itself
// when fn returns false. A thrown error is reported once and polling goes on.
export function poller(fn, ms, onError) {
  let timer = null;
  let stopped = false;
  async function tick() {
    if (stopped) return;
    let again = true;
    try {
      again = (await fn()) !== false;
    } catch (e) {
      if (onError) onError(e);
    }
    if (!stopped && again) timer = setTimeout(tick, typeof ms === 'function' ? ms() : ms);
  }
  tick();
  return {
    stop() {
      stopped = true;
      clearTimeout(timer);
    },
  };
}

// "…or paste a document": a JSON document (as the CLI reads it) that, when
// not empty, is sent instead of what the form's fields build.
export function documentBox(summary, placeholder) {
  const text = h('textarea', { name: 'document', rows: 8, spellcheck: 'false', placeholder, class: 'document' });
  const el = h('details', { class: 'advanced document-box' }, h('summary', {}, summary), text);
  return {
    el,
    // undefined when empty; throws {message} when it is not JSON
    read() {
      const v = text.value.trim();
      if (!v) return undefined;
      try {
        return JSON.parse(v);
      } catch (e) {
        throw Object.assign(new Error(`the document is not JSON: ${e.message}`), { field: null });
      }
    },
  };
}
