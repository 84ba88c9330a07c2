// uPlot wrappers: responsive width, axis labels with units, vertical markers
// (update instants, movement starts) drawn by a uPlot draw hook.
import uPlot from '../vendor/uplot/uPlot.esm.js';

export { uPlot };

export const PALETTE = ['#1f6fb4', '#d9622b', '#2e9d4e', '#9b4fb8', '#b8962e', '#c23b5a', '#3aa6a0'];

// markers(): [{x, color, dash, width}] in x-axis units.
function markersPlugin(markers) {
  return {
    hooks: {
      draw: [
        (u) => {
          const list = markers();
          if (!list || list.length === 0) return;
          const { ctx } = u;
          const top = u.bbox.top;
          const bottom = u.bbox.top + u.bbox.height;
          ctx.save();
          for (const m of list) {
            const x = Math.round(u.valToPos(m.x, 'x', true)) + 0.5;
            if (x < u.bbox.left || x > u.bbox.left + u.bbox.width) continue;
            ctx.strokeStyle = m.color || 'rgba(200,40,40,0.55)';
            ctx.lineWidth = (m.width || 1) * devicePixelRatio;
            ctx.setLineDash((m.dash || []).map((d) => d * devicePixelRatio));
            ctx.beginPath();
            ctx.moveTo(x, top);
            ctx.lineTo(x, bottom);
            ctx.stroke();
          }
          ctx.restore();
        },
      ],
    },
  };
}

// A line plot that follows its container's width.
// series: [{label, color, dash, points: bool (points only), width, stepped,
// spanGaps: bool (join across nulls, for series on a shared x of several)}]
// data: [xs, ys1, ys2, ...]
export function plot(container, opts) {
  const {
    title, xLabel, yLabel, series, data, markers, xLog = false, yLog = false,
    height = 220, sync, xTime = false, yRange, xIntegers = false,
  } = opts;
  const width = Math.max(260, container.clientWidth || 600);
  const s = [{ label: xLabel }];
  series.forEach((d, i) => {
    const color = d.color || PALETTE[i % PALETTE.length];
    const entry = {
      label: d.label,
      stroke: color,
      width: d.width ?? 1.5,
      dash: d.dash,
      spanGaps: !!d.spanGaps,
      points: { show: !!d.points, size: d.pointSize || 5, fill: color, stroke: color },
    };
    if (d.points && !d.line) entry.paths = () => null;
    if (d.stepped) entry.paths = uPlot.paths.stepped({ align: 1 });
    if (d.value) entry.value = d.value;
    s.push(entry);
  });
  const plugins = markers ? [markersPlugin(markers)] : [];
  const u = new uPlot(
    {
      title,
      width,
      height,
      plugins,
      cursor: sync ? { sync: { key: sync } } : {},
      scales: {
        x: { time: xTime, distr: xLog ? 3 : 1 },
        y: { distr: yLog ? 3 : 1, ...(yRange ? { range: yRange } : {}) },
      },
      axes: [
        { label: xLabel, stroke: '#444', grid: { stroke: '#eee' }, ...(xIntegers ? { incrs: [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000] } : {}) },
        { label: yLabel, stroke: '#444', grid: { stroke: '#eee' }, size: 60 },
      ],
      series: s,
    },
    data,
    container,
  );
  const ro = new ResizeObserver(() => {
    const w = Math.max(260, container.clientWidth);
    if (Math.abs(w - u.width) > 2) u.setSize({ width: w, height });
  });
  ro.observe(container);
  u.floatarmDestroy = () => {
    ro.disconnect();
    u.destroy();
  };
  return u;
}

export function destroy(u) {
  if (u && u.floatarmDestroy) u.floatarmDestroy();
}
