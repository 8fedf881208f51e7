// The shared camera of the two views: an orbit around a target, as pure
// functions of a small state, and the pointer handling that changes it.

// Spherical angles in radians: `azimuth` about +y, `elevation` above the xz plane.
export function orbitState(center, radius, azimuthDeg = 30, elevationDeg = 20) {
  return {
    target: center.slice(),
    // The bounding sphere fills a 35-degree field of view: r / sin(17.5°) is 3.3 r.
    distance: 3.4 * Math.max(radius, 1e-30),
    azimuth: (azimuthDeg * Math.PI) / 180,
    elevation: (elevationDeg * Math.PI) / 180,
  };
}

export function cameraPosition(s) {
  const c = Math.cos(s.elevation);
  return [
    s.target[0] + s.distance * c * Math.sin(s.azimuth),
    s.target[1] + s.distance * Math.sin(s.elevation),
    s.target[2] + s.distance * c * Math.cos(s.azimuth),
  ];
}

const LIMIT = Math.PI / 2 - 1e-3;

// Drag by (dx, dy) pixels: rotate (0.01 rad per pixel), elevation clamped
// short of the poles so that "up" stays defined.
export function rotate(s, dx, dy) {
  return { ...s, azimuth: s.azimuth - 0.01 * dx,
           elevation: Math.min(LIMIT, Math.max(-LIMIT, s.elevation + 0.01 * dy)) };
}

// Wheel: each step of 100 scales the distance by 1.1.
export function zoom(s, delta) {
  return { ...s, distance: s.distance * Math.pow(1.1, delta / 100) };
}

// Shift-drag: move the target in the view plane by the dragged fraction of
// the view (`right`, `up`: the camera's unit axes).
export function pan(s, dx, dy, right, up, viewHeight) {
  const k = (s.distance * 0.8) / Math.max(1, viewHeight);
  return { ...s, target: [0, 1, 2].map((i) => s.target[i] - k * (dx * right[i] - dy * up[i])) };
}

// "front", "back", "left", "right", "top", "iso", or "AZIMUTH,ELEVATION" in degrees.
export function parseView(text) {
  const named = { front: [0, 0], back: [180, 0], left: [-90, 0], right: [90, 0], top: [0, 89], iso: [30, 20] };
  if (!text) return named.iso;
  if (named[text]) return named[text];
  const m = /^(-?\d+(?:\.\d+)?),(-?\d+(?:\.\d+)?)$/.exec(text);
  if (!m) throw new Error(`unknown view '${text}'`);
  return [Number(m[1]), Number(m[2])];
}

// Binds pointer and wheel events of `element` to `get`/`set` of the shared state.
export function bindPointer(element, get, set, axes) {
  let last = null;
  element.addEventListener('pointerdown', (e) => { last = [e.clientX, e.clientY, e.shiftKey || e.button === 2]; element.setPointerCapture(e.pointerId); });
  element.addEventListener('pointerup', () => { last = null; });
  element.addEventListener('contextmenu', (e) => e.preventDefault());
  element.addEventListener('pointermove', (e) => {
    if (!last) return;
    const dx = e.clientX - last[0], dy = e.clientY - last[1];
    const [right, up] = axes();
    set(last[2] ? pan(get(), dx, dy, right, up, element.clientHeight) : rotate(get(), dx, dy));
    last = [e.clientX, e.clientY, last[2]];
  });
  element.addEventListener('wheel', (e) => { e.preventDefault(); set(zoom(get(), e.deltaY)); }, { passive: false });
}
