// A perceptual colour scale (viridis stops, reversed: small error = light
// green-yellow, large error = dark purple) and a log mapping for errors in cm.

const VIRIDIS = [
  [68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142],
  [31, 158, 137], [53, 183, 121], [109, 205, 89], [180, 222, 44], [253, 231, 37],
];

export function viridis(t) {
  const x = Math.min(1, Math.max(0, t)) * (VIRIDIS.length - 1);
  const i = Math.min(VIRIDIS.length - 2, Math.floor(x));
  const f = x - i;
  const a = VIRIDIS[i];
  const b = VIRIDIS[i + 1];
  const c = a.map((v, k) => Math.round(v + (b[k] - v) * f));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
}

// Errors from 0.1 cm (best) to 400 cm (the paper arm's reach) on a log scale.
export const ERROR_SCALE_CM = { min: 0.1, max: 400 };

export function errorColour(errorCm) {
  if (errorCm === null || errorCm === undefined || !Number.isFinite(errorCm)) return '#ccc';
  const lo = Math.log10(ERROR_SCALE_CM.min);
  const hi = Math.log10(ERROR_SCALE_CM.max);
  const t = (Math.log10(Math.max(errorCm, ERROR_SCALE_CM.min)) - lo) / (hi - lo);
  return viridis(1 - t);
}

// Dark text on light cells, light text on dark ones.
export function textColourFor(errorCm) {
  if (errorCm === null || errorCm === undefined || !Number.isFinite(errorCm)) return '#333';
  const lo = Math.log10(ERROR_SCALE_CM.min);
  const hi = Math.log10(ERROR_SCALE_CM.max);
  const t = (Math.log10(Math.max(errorCm, ERROR_SCALE_CM.min)) - lo) / (hi - lo);
  return t > 0.45 ? '#fff' : '#111';
}
