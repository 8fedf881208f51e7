// Colour maps for the per-vertex scalars (angle, cotan-weight sign,
// distance): pure functions from values to RGB triples in [0, 1].

// Piecewise-linear interpolation through `stops` ([t, [r, g, b]], t rising).
export function rampColor(stops, t) {
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0));
  for (let i = 1; i < stops.length; ++i) {
    if (x <= stops[i][0]) {
      const [t0, c0] = stops[i - 1];
      const [t1, c1] = stops[i];
      const u = t1 > t0 ? (x - t0) / (t1 - t0) : 0;
      return [0, 1, 2].map((k) => c0[k] + u * (c1[k] - c0[k]));
    }
  }
  return stops[stops.length - 1][1].slice();
}

// Small angles red, 60 degrees (equilateral) white, large angles blue: the
// paper's 30 and 120 degree marks fall in the saturated ends.
export const ANGLE_STOPS = [
  [0, [0.75, 0.05, 0.05]],
  [30 / 60, [0.95, 0.55, 0.45]],
  [1, [0.95, 0.95, 0.95]],
];

// Per-vertex smallest corner angle (degrees) -> colours; 60 and above white.
export function angleColors(minAngles) {
  const out = new Float32Array(minAngles.length * 3);
  for (let i = 0; i < minAngles.length; ++i)
    out.set(rampColor(ANGLE_STOPS, minAngles[i] / 60), 3 * i);
  return out;
}

// Sign classes of the C++ side: 0 every incident edge has a positive cotan
// weight, 1 some weight is zero (a tie), 2 some weight is negative (NLD).
export const SIGN_COLORS = [[0.35, 0.7, 0.4], [0.95, 0.8, 0.2], [0.85, 0.1, 0.1]];

export function signColors(signs) {
  const out = new Float32Array(signs.length * 3);
  for (let i = 0; i < signs.length; ++i) out.set(SIGN_COLORS[Math.min(signs[i], 2)], 3 * i);
  return out;
}

export const DISTANCE_STOPS = [
  [0, [0.85, 0.85, 0.9]],
  [0.5, [0.95, 0.6, 0.2]],
  [1, [0.6, 0.0, 0.3]],
];

// Distances -> colours, scaled by the largest (0 stays the neutral colour,
// so a mesh that did not move is uniformly neutral).
export function distanceColors(distances) {
  let max = 0;
  for (const d of distances) if (d > max) max = d;
  const out = new Float32Array(distances.length * 3);
  for (let i = 0; i < distances.length; ++i)
    out.set(rampColor(DISTANCE_STOPS, max > 0 ? distances[i] / max : 0), 3 * i);
  return { colors: out, max };
}
