// The delmesh report page: the input and the output side by side with one
// camera, the highlighted elements as separate layers, toggles, colourings,
// histograms, the Table 1 row and the statistics. The data is the JSON in
// <script id="delmesh-data">, its arrays' base64 in <script id="delmesh-blobs">
// (layout: docs/design.md, "The report page").

import * as THREE from 'three';
import { decodeArray, sharedPositions, patchTriangles } from './decode.js';
import { angleColors, signColors, distanceColors } from './colormap.js';
import { histogramSvg, parseMarkdownTable, escapeXml } from './histogram.js';
import { orbitState, cameraPosition, bindPointer, parseView } from './orbit.js';
import { antialiasFor } from './quality.js';

const KIND_COLORS = { tetrefine: '#1f5fff', boundary: '#00c000', feature: '#ff8c00', preserve: '#b000b0', added: '#202020' };
const LAYER_COLORS = { nld: '#e00000', folded: '#ff00ff', selfint: '#ff00ff', voronoi: '#009090' };
const SURFACE_GREY = [0.78, 0.78, 0.8];

const $ = (id) => document.getElementById(id);

// The base64 text of every array (<script id="delmesh-blobs">), read once.
let blobs = '';
const decode = (encoded) => decodeArray(encoded, blobs);

function segments(array, color) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(array, 3));
  return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color }));
}

// The surface of a side; the output may be sent as a patch on the input's.
function surfaceArrays(mesh, input) {
  if (mesh.shared_vertices === undefined)
    return [decode(mesh.positions), decode(mesh.triangles)];
  const p = mesh.triangle_patch;
  const positions = sharedPositions(input.positions, mesh.shared_vertices, decode(mesh.positions));
  // Where most faces changed the list is sent whole, not as a patch.
  if (!p) return [positions, decode(mesh.triangles)];
  return [positions,
    patchTriangles(input.triangles, { faces: p.faces, changed: decode(p.changed),
      changedTriangles: decode(p.changed_triangles), appended: decode(p.appended) })];
}

function buildSide(mesh, canvas, side, input, antialias) {
  const [positions, triangles] = surfaceArrays(mesh, input);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  geometry.setIndex(new THREE.BufferAttribute(triangles, 1));
  geometry.computeVertexNormals();
  const colors = new Float32Array(positions.length);
  geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
  geometry.computeBoundingSphere();

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  const surface = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({
    vertexColors: true, side: THREE.DoubleSide,
    polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 }));
  scene.add(surface);
  const wire = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ color: 0x808080, wireframe: true }));
  wire.visible = false;
  // Opaque, so that the highlighted layers (renderOrder 2) draw over it:
  // three draws transparent objects after every opaque one.
  wire.renderOrder = 1;
  scene.add(wire);
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  const camera = new THREE.PerspectiveCamera(35, 1, 1e-3, 1e3);
  const light = new THREE.DirectionalLight(0xffffff, 2.2);
  light.position.set(0.3, 0.6, 1);
  camera.add(light);
  scene.add(camera);

  const layers = {};
  const counts = {};
  const addSegments = (name, key) => {
    const array = decode(mesh[key]);
    if (!array) return;
    counts[name] = array.length / 6;
    addLayer(name, segments(array, LAYER_COLORS[name]));
  };
  const addLayer = (name, obj) => { obj.renderOrder = 2; layers[name] = obj; scene.add(obj); };
  addSegments('nld', 'nld');
  addSegments('folded', 'folded');
  addSegments('voronoi', 'voronoi');
  const selfint = decode(mesh.selfint);
  if (selfint) {
    counts.selfint = selfint.length / 9;
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(selfint, 3));
    addLayer('selfint', new THREE.Mesh(g, new THREE.MeshBasicMaterial({ color: LAYER_COLORS.selfint, side: THREE.DoubleSide, depthFunc: THREE.AlwaysDepth })));
  }
  const added = decode(mesh.added);
  if (added) {
    const kinds = decode(mesh.added_kind);
    const names = mesh.kind_names;
    counts.added = added.length / 3;
    counts.kinds = Object.fromEntries(names.map((n) => [n, 0]));
    const c = new Float32Array(added.length);
    kinds.forEach((k, i) => {
      counts.kinds[names[k]] += 1;
      const col = new THREE.Color(KIND_COLORS[names[k]] ?? '#000');
      c.set([col.r, col.g, col.b], 3 * i);
    });
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(added, 3));
    g.setAttribute('color', new THREE.BufferAttribute(c, 3));
    addLayer('added', new THREE.Points(g, new THREE.PointsMaterial({ size: 6, sizeAttenuation: false, vertexColors: true })));
  }
  const scalars = {
    angle: decode(mesh.min_angle),
    sign: decode(mesh.sign),
    distance: decode(mesh.distance),
  };
  const renderer = new THREE.WebGLRenderer({ canvas, antialias, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  return { side, scene, camera, renderer, surface, wire, layers, counts, scalars, geometry, canvas,
    vertices: positions.length / 3, positions, triangles };
}

function setColors(view, mode) {
  const attr = view.geometry.getAttribute('color');
  const n = view.vertices;
  let colors = null;
  if (mode === 'angle' && view.scalars.angle) colors = angleColors(view.scalars.angle);
  else if (mode === 'sign' && view.scalars.sign) colors = signColors(view.scalars.sign);
  else if (mode === 'distance') colors = distanceColors(view.scalars.distance ?? new Float32Array(n)).colors;
  if (!colors) {
    colors = new Float32Array(3 * n);
    for (let i = 0; i < n; ++i) colors.set(SURFACE_GREY, 3 * i);
  }
  attr.array.set(colors);
  attr.needsUpdate = true;
}

function countRows(stats, views) {
  const [input, output] = views.map((v) => v.counts);
  const rows = [
    ['NLD edges (input)', 'count-nld-input', input.nld ?? 0],
    ['NLD edges (output)', 'count-nld-output', output.nld ?? 0],
    ['added vertices', 'count-added', output.added ?? 0],
  ];
  for (const [kind, n] of Object.entries(output.kinds ?? {}))
    rows.push([`&nbsp;&nbsp;${escapeXml(kind)} <span class="swatch" style="background:${KIND_COLORS[kind] ?? '#000'}"></span>`, `count-added-${kind}`, n]);
  rows.push(['folded edges (input / output)', 'count-folded', `${input.folded ?? 0} / ${output.folded ?? 0}`]);
  rows.push(['self-intersecting faces (input / output)', 'count-selfint',
    output.selfint === undefined ? 'not computed (--surface-report)' : `${input.selfint ?? 0} / ${output.selfint}`]);
  rows.push(['Voronoi segments (output)', 'count-voronoi', output.voronoi === undefined ? 'not computed' : output.voronoi]);
  return rows.map(([label, id, value]) => `<tr><td>${label}</td><td id="${id}">${value}</td></tr>`).join('');
}

function main() {
  const timings = { start: performance.now() };
  const data = JSON.parse($('delmesh-data').textContent);
  blobs = $('delmesh-blobs')?.textContent ?? '';
  timings.parsed = performance.now();
  const stats = data.stats;
  const render = data.render ?? null;
  if (render) document.body.classList.add('render');
  const views = [];
  const sides = render ? render.sides : ['input', 'output'];
  let inputArrays = null;
  const antialias = antialiasFor(data.meshes);
  for (const side of sides) {
    const canvas = document.createElement('canvas');
    canvas.className = 'view';
    canvas.id = `view-${side}`;
    const box = document.createElement('div');
    box.className = 'viewbox';
    box.innerHTML = `<div class="caption">${side === 'input' ? 'input' : 'output'}: ${data.meshes[side].vertices} vertices, ${data.meshes[side].faces} faces${data.meshes[side].decimated ? ` (preview: ${data.meshes[side].shown_faces} faces)` : ''}</div>`;
    box.appendChild(canvas);
    $('views').appendChild(box);
    // The output's patch needs the input's arrays, even when only the output is shown.
    if (side === 'output' && data.meshes.output.shared_vertices !== undefined && !inputArrays) {
      const [positions, triangles] = surfaceArrays(data.meshes.input, null);
      inputArrays = { positions, triangles };
    }
    const view = buildSide(data.meshes[side], canvas, side, inputArrays, antialias);
    if (side === 'input') inputArrays = { positions: view.positions, triangles: view.triangles };
    views.push(view);
  }
  timings.built = performance.now();
  // One camera state for both views, framed on the input.
  const sphere = views[0].geometry.boundingSphere;
  const [az, el] = parseView(render?.view ?? data.view ?? 'iso');
  let state = orbitState(sphere.center.toArray(), sphere.radius, az, el);
  const near = sphere.radius * 0.01;
  let pending = false;
  let frames = 0;
  const draw = () => {
    pending = false;
    frames += 1;
    if (window.delmeshPage) window.delmeshPage.frames = frames;
    for (const v of views) {
      const w = v.canvas.clientWidth, h = v.canvas.clientHeight;
      if (v.canvas.width !== w || v.canvas.height !== h) v.renderer.setSize(w, h, false);
      v.camera.aspect = w / Math.max(1, h);
      v.camera.near = near;
      v.camera.far = state.distance + 4 * sphere.radius;
      v.camera.position.fromArray(cameraPosition(state));
      v.camera.lookAt(new THREE.Vector3().fromArray(state.target));
      v.camera.updateProjectionMatrix();
      v.renderer.render(v.scene, v.camera);
    }
  };
  const redraw = () => { if (!pending) { pending = true; requestAnimationFrame(draw); } };
  const axes = () => {
    const m = views[0].camera.matrixWorld.elements;
    return [[m[0], m[1], m[2]], [m[4], m[5], m[6]]];
  };
  for (const v of views) bindPointer(v.canvas, () => state, (s) => { state = s; redraw(); }, axes);
  window.addEventListener('resize', redraw);

  // Toggles: each shows or hides one layer in both views.
  const toggles = { wireframe: false, nld: true, added: true, folded: false, selfint: false, voronoi: false };
  if (render) Object.assign(toggles, render.layers);
  const apply = () => {
    for (const v of views) {
      v.wire.visible = toggles.wireframe;
      for (const [name, obj] of Object.entries(v.layers)) obj.visible = Boolean(toggles[name]);
    }
    redraw();
  };
  for (const name of Object.keys(toggles)) {
    const box = $(`toggle-${name}`);
    if (!box) continue;
    box.checked = toggles[name];
    const present = views.some((v) => v.layers[name] || name === 'wireframe');
    box.disabled = !present;
    box.addEventListener('change', () => { toggles[name] = box.checked; apply(); });
  }
  const mode = $('color-mode');
  const recolor = () => { for (const v of views) setColors(v, render?.color ?? mode.value); redraw(); };
  mode.addEventListener('change', recolor);
  recolor();
  apply();

  if (render) {
    // A picture says what its marks are.
    for (const v of views) {
      const c = v.counts, parts = [v.side];
      if (toggles.nld) parts.push(`${c.nld ?? 0} NLD edges (red)`);
      if (toggles.added && v.side === 'output') parts.push(`${c.added ?? 0} added vertices`);
      if (toggles.voronoi && v.side === 'output') parts.push('Voronoi cells');
      v.canvas.parentElement.querySelector('.caption').textContent = parts.join(', ');
    }
  }
  $('counts').innerHTML = countRows(stats, views);
  $('hist-before').innerHTML = histogramSvg(data.meshes.input.angle_histogram, { title: 'corner angles, input (degrees)' });
  $('hist-after').innerHTML = histogramSvg(data.meshes.output.angle_histogram, { title: 'corner angles, output (degrees)', color: '#3a9a5a' });
  const table = parseMarkdownTable(stats.report.table ?? '');
  $('table1').innerHTML = table.header.length === 0 ? '<p>(no Table 1 row: the report compares two given meshes)</p>' :
    `<table><tr>${table.header.map((h) => `<th>${escapeXml(h)}</th>`).join('')}</tr>${table.rows.map((r) => `<tr>${r.map((c) => `<td>${escapeXml(c)}</td>`).join('')}</tr>`).join('')}</table>`;
  $('stats').textContent = JSON.stringify(stats, null, 2);
  $('title').textContent = `delmesh report: ${stats.report.input_path ?? 'generated'}`;
  const notes = data.notes ?? [];
  $('notes').innerHTML = notes.map((n) => `<li>${escapeXml(n)}</li>`).join('');
  $('notes').hidden = notes.length === 0;
  draw();
  timings.drawn = performance.now();
  // Milliseconds since the navigation started, for web/measure_ready.mjs.
  // frames: how many times the views were drawn, so that a test can wait for a redraw.
  window.delmeshPage = { counts: Object.fromEntries(views.map((v) => [v.side, v.counts])), timings, frames };
  document.body.dataset.ready = 'true';
}

try {
  main();
} catch (e) {
  document.body.dataset.ready = 'error';
  const box = $('error');
  box.hidden = false;
  box.textContent = `The report could not be shown: ${e.message}`;
  console.error(e);
}
