// Unit tests of the page's pure functions and of the build step (node --test).
import test from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import vm from 'node:vm';
import { base64ToBytes, decodeArray, sharedPositions, patchTriangles } from '../src/decode.js';
import { rampColor, angleColors, signColors, distanceColors, SIGN_COLORS } from '../src/colormap.js';
import { rebin, percentBelow, histogramSvg, parseMarkdownTable } from '../src/histogram.js';
import { orbitState, cameraPosition, rotate, zoom, parseView } from '../src/orbit.js';
import { ANTIALIAS_BUDGET, drawnElements, antialiasFor } from '../src/quality.js';
import { bundle, parseModule, stripDocComments } from '../bundle.mjs';
import { scriptSafe, cppPieces } from '../build.mjs';

const b64 = (typed) => Buffer.from(typed.buffer, typed.byteOffset, typed.byteLength).toString('base64');

test('decodeArray round-trips Float32, Uint32 and Uint8 arrays', () => {
  const f = new Float32Array([1.5, -2.25, 3e-8, 1e30]);
  assert.deepEqual(decodeArray({ type: 'f32', count: 4, data: b64(f) }), f);
  const u = new Uint32Array([0, 1, 4294967295, 123456789]);
  assert.deepEqual(decodeArray({ type: 'u32', count: 4, data: b64(u) }), u);
  const k = new Uint8Array([0, 3, 255]);
  assert.deepEqual(decodeArray({ type: 'u8', count: 3, data: b64(k) }), k);
  assert.equal(decodeArray(null), null);
});

test('decodeArray refuses a count that disagrees with the bytes, and unknown types', () => {
  const f = new Float32Array([1, 2, 3]);
  assert.throws(() => decodeArray({ type: 'f32', count: 4, data: b64(f) }), /has 12 bytes/);
  assert.throws(() => decodeArray({ type: 'f64', count: 1, data: b64(f) }), /unknown array type/);
});

test('decodeArray reads its stretch of the blobs text, and refuses one past its end', () => {
  const f = new Float32Array([1.5, -2.25, 7]);  // 12 bytes: 16 characters
  const k = new Uint8Array([9, 8]);             // 2 bytes: 4 characters, padded
  const u = new Uint32Array([5, 4294967295]);   // 8 bytes: 12 characters, padded
  const blobs = b64(f) + b64(k) + b64(u);
  assert.deepEqual(decodeArray({ type: 'f32', count: 3, offset: 0, chars: 16 }, blobs), f);
  assert.deepEqual(decodeArray({ type: 'u8', count: 2, offset: 16, chars: 4 }, blobs), k);
  assert.deepEqual(decodeArray({ type: 'u32', count: 2, offset: 20, chars: 12 }, blobs), u);
  assert.throws(() => decodeArray({ type: 'u32', count: 2, offset: 24, chars: 12 }, blobs), /runs past/);
  assert.throws(() => decodeArray({ type: 'u32', count: 3, offset: 20, chars: 12 }, blobs), /has 8 bytes/);
});

test('base64ToBytes decodes every byte value', () => {
  const all = Uint8Array.from({ length: 256 }, (_, i) => i);
  assert.deepEqual(base64ToBytes(Buffer.from(all).toString('base64')), all);
});

test('rampColor interpolates between stops and clamps outside [0, 1]', () => {
  const stops = [[0, [0, 0, 0]], [0.5, [1, 0, 0]], [1, [1, 1, 1]]];
  assert.deepEqual(rampColor(stops, 0.25), [0.5, 0, 0]);
  assert.deepEqual(rampColor(stops, 0.75), [1, 0.5, 0.5]);
  assert.deepEqual(rampColor(stops, -3), [0, 0, 0]);
  assert.deepEqual(rampColor(stops, 7), [1, 1, 1]);
  assert.deepEqual(rampColor(stops, NaN), [0, 0, 0]);
});

test('angle colours: small angles are redder than 60 degrees, which is white-ish', () => {
  const c = angleColors(new Float32Array([5, 30, 60, 90]));
  assert.ok(c[0] - c[1] > 0.5, 'a 5-degree corner is red');
  assert.ok(c[6] > 0.9 && c[7] > 0.9 && c[8] > 0.9, '60 degrees is light');
  assert.deepEqual([...c.slice(6, 9)], [...c.slice(9, 12)], 'above 60 degrees as at 60');
  assert.ok(c[1] < c[4] && c[4] < c[7], 'green rises with the angle');
});

test('sign colours follow the three classes', () => {
  const c = signColors(new Uint8Array([0, 1, 2]));
  for (let k = 0; k < 3; ++k) assert.deepEqual([...c.slice(3 * k, 3 * k + 3)].map((x) => x.toFixed(3)), SIGN_COLORS[k].map((x) => x.toFixed(3)));
});

test('distance colours scale by the largest distance; zero stays neutral', () => {
  const { colors, max } = distanceColors(new Float32Array([0, 0.5, 2]));
  assert.equal(max, 2);
  assert.notDeepEqual([...colors.slice(0, 3)], [...colors.slice(6, 9)]);
  const flat = distanceColors(new Float32Array([0, 0])).colors;
  assert.deepEqual([...flat.slice(0, 3)], [...flat.slice(3, 6)]);
});

test('rebin sums groups and percentBelow counts whole bins', () => {
  assert.deepEqual(rebin([1, 2, 3, 4, 5], 2), [3, 7, 5]);
  const counts = new Array(180).fill(0);
  counts[10] = 1; counts[29] = 1; counts[30] = 2;
  assert.equal(percentBelow(counts, 30), 50);
  assert.equal(percentBelow(new Array(180).fill(0), 30), 0);
});

test('histogramSvg draws one bar per non-empty 2-degree bin and the 30/120 marks', () => {
  const counts = new Array(180).fill(0);
  counts[10] = 4; counts[11] = 1; counts[60] = 9; counts[150] = 2;
  const svg = histogramSvg(counts, { title: 'a<b' });
  assert.equal((svg.match(/class="bar"/g) || []).length, 3);
  assert.equal((svg.match(/class="mark"/g) || []).length, 2);
  assert.match(svg, /30°/);
  assert.match(svg, /120°/);
  assert.match(svg, /a&lt;b/);
  // The tallest bar is the 60-degree one, and bars lie between the marks' x range ends.
  const heights = [...svg.matchAll(/class="bar" x="([\d.]+)" y="[\d.]+" width="[\d.]+" height="([\d.]+)"/g)].map((m) => [Number(m[1]), Number(m[2])]);
  const tallest = heights.reduce((a, b) => (b[1] > a[1] ? b : a));
  const x30 = Number(/class="mark" x1="([\d.]+)"/.exec(svg)[1]);
  assert.ok(tallest[0] > x30, 'the 60-degree bar is right of the 30-degree mark');
});

test('antialiasing only while the drawn triangles and segments fit the budget', () => {
  const side = (faces, nldSegments) => ({ shown_faces: faces, nld: { count: 6 * nldSegments }, folded: { count: 0 }, voronoi: null });
  const small = { input: side(1000, 10), output: side(1200, 0) };
  assert.equal(drawnElements(small), 2210);
  assert.equal(antialiasFor(small), true);
  const edge = { input: side(ANTIALIAS_BUDGET / 2, 0), output: side(ANTIALIAS_BUDGET / 2, 0) };
  assert.equal(antialiasFor(edge), true);
  edge.output.nld.count = 6;
  assert.equal(antialiasFor(edge), false);
  // A render page may carry one side only.
  assert.equal(antialiasFor({ output: side(ANTIALIAS_BUDGET + 1, 0) }), false);
});

test('parseMarkdownTable reads the header and the rows', () => {
  const t = parseMarkdownTable('| Mesh | #E |\n|---|---:|\n| knot | 12 |\n');
  assert.deepEqual(t, { header: ['Mesh', '#E'], rows: [['knot', '12']] });
  assert.deepEqual(parseMarkdownTable(''), { header: [], rows: [] });
});

test('the orbit camera keeps its distance, and rotate clamps the elevation', () => {
  const s = orbitState([1, 2, 3], 1, 30, 20);
  const p = cameraPosition(s);
  assert.ok(Math.abs(Math.hypot(p[0] - 1, p[1] - 2, p[2] - 3) - s.distance) < 1e-12);
  const up = rotate(s, 0, 1e6);
  assert.ok(up.elevation < Math.PI / 2 && up.elevation > 1.5);
  assert.ok(Math.abs(zoom(s, 100).distance - 1.1 * s.distance) < 1e-12);
  const front = cameraPosition(orbitState([0, 0, 0], 1, ...parseView('front')));
  assert.ok(Math.abs(front[0]) < 1e-12 && Math.abs(front[1]) < 1e-12 && front[2] > 0);
  assert.deepEqual(parseView('45,-10'), [45, -10]);
  assert.throws(() => parseView('sideways'), /unknown view/);
});

test('bundle links named, aliased and namespace imports and re-exports', () => {
  const dir = mkdtempSync(path.join(tmpdir(), 'bundle-'));
  writeFileSync(path.join(dir, 'a.js'), 'export const one = 1;\nfunction two() { return 2; }\nexport { two as deux };\n');
  writeFileSync(path.join(dir, 'b.js'), "import { one, deux as two } from './a.js';\nexport { one } from './a.js';\nexport function three() { return one + two(); }\n");
  writeFileSync(path.join(dir, 'main.js'), "import * as B from './b.js';\nglobalThis.result = [B.one, B.three()];\n");
  const context = {};
  vm.runInNewContext(bundle(path.join(dir, 'main.js')), context);
  assert.deepEqual(Array.from(context.result), [1, 3]);
});

test('bundle refuses module syntax it does not handle', () => {
  assert.throws(() => parseModule('export default 3;\n', 'x.js'), /unsupported module syntax/);
  assert.throws(() => parseModule('const u = import.meta.url;\n', 'x.js'), /unsupported/);
  assert.throws(() => parseModule("const m = import('./m.js');\n", 'x.js'), /unsupported/);
});

test('scriptSafe keeps a script element closed, and cppPieces splits at line ends', () => {
  assert.equal(scriptSafe("s = '</script>'; t = '<!--';"), "s = '<\\/script>'; t = '<\\!--';");
  const text = 'a'.repeat(50) + '\n' + 'b'.repeat(50) + '\n';
  const pieces = cppPieces(text, 60);
  assert.equal((pieces.match(/R"dmpage\(/g) || []).length, 2);
  assert.throws(() => cppPieces('x)dmpage"y\n'), /delimiter/);
});

test('stripDocComments removes laid-out JSDoc blocks only, and keeps licences', () => {
  const text = [
    '/**', ' * @license MIT', ' */', 'const a = 1;', '  /**', '   * Docs.', '   */', 'const b = 2;',
    '/**', ' * not closed on a line of its own */ const c = 3;', 'const s = `/**`;',
  ].join('\n');
  const out = stripDocComments(text).split('\n');
  assert.deepEqual(out, ['/**', ' * @license MIT', ' */', 'const a = 1;', 'const b = 2;',
    '/**', ' * not closed on a line of its own */ const c = 3;', 'const s = `/**`;']);
});

test('sharedPositions and patchTriangles rebuild the output from the input', () => {
  const input = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0]);
  assert.deepEqual([...sharedPositions(input, 4, new Float32Array([2, 2, 2]))], [...input, 2, 2, 2]);
  const tri = new Uint32Array([0, 1, 2, 1, 3, 2]);
  // A swap changed face 1, a split appended a face.
  const out = patchTriangles(tri, { faces: 3, changed: new Uint32Array([1]), changedTriangles: new Uint32Array([1, 4, 2]), appended: new Uint32Array([4, 3, 2]) });
  assert.deepEqual([...out], [0, 1, 2, 1, 4, 2, 4, 3, 2]);
  // Fewer faces than the input: truncated.
  assert.deepEqual([...patchTriangles(tri, { faces: 1, changed: new Uint32Array(), changedTriangles: new Uint32Array(), appended: new Uint32Array() })], [0, 1, 2]);
  assert.throws(() => patchTriangles(tri, { faces: 3, changed: new Uint32Array(), changedTriangles: new Uint32Array(), appended: new Uint32Array() }), /gives 2 faces/);
  assert.throws(() => patchTriangles(tri, { faces: 1, changed: new Uint32Array([1]), changedTriangles: new Uint32Array([0, 0, 0]), appended: new Uint32Array() }), /past the 1 common/);
});
