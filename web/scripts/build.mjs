// Builds web/dist from web/src and the npm packages in node_modules: plain ES
// modules copied as they are (no bundler), uPlot's ES module and CSS under
// dist/vendor. Files whose content did not change are not rewritten, so a
// second run is a no-op. Nothing is fetched: the packages come from `npm ci`.
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { dirname, join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';

const web = join(dirname(fileURLToPath(import.meta.url)), '..');
const src = join(web, 'src');
const dist = join(web, 'dist');
const modules = join(web, 'node_modules');

const vendor = [
  ['uplot/dist/uPlot.esm.js', 'vendor/uplot/uPlot.esm.js'],
  ['uplot/dist/uPlot.min.css', 'vendor/uplot/uPlot.min.css'],
  ['uplot/LICENSE', 'vendor/uplot/LICENSE'],
];

const wanted = new Map(); // dist-relative path -> source file

function walk(dir) {
  for (const name of readdirSync(dir)) {
    const p = join(dir, name);
    if (statSync(p).isDirectory()) walk(p);
    else wanted.set(relative(src, p), p);
  }
}
walk(src);
for (const [from, to] of vendor) {
  const p = join(modules, from);
  if (!existsSync(p)) {
    console.error(`build-web: ${relative(web, p)} is missing: run npm ci in web/ (scripts/build-web.sh does)`);
    process.exit(1);
  }
  wanted.set(to, p);
}

const digest = (buf) => createHash('sha256').update(buf).digest('hex');
let written = 0;
for (const [rel, from] of wanted) {
  const to = join(dist, rel);
  const data = readFileSync(from);
  if (existsSync(to) && digest(readFileSync(to)) === digest(data)) continue;
  mkdirSync(dirname(to), { recursive: true });
  writeFileSync(to, data);
  written += 1;
}

// drop files no longer produced
let removed = 0;
function prune(dir) {
  if (!existsSync(dir)) return;
  for (const name of readdirSync(dir)) {
    const p = join(dir, name);
    if (statSync(p).isDirectory()) {
      prune(p);
      if (readdirSync(p).length === 0) rmSync(p, { recursive: true });
    } else if (!wanted.has(relative(dist, p))) {
      rmSync(p);
      removed += 1;
    }
  }
}
prune(dist);
console.log(`build-web: web/dist has ${wanted.size} files (${written} written, ${removed} removed)`);
