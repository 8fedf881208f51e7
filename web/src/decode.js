// Decoding of the report's binary arrays: little-endian typed arrays written
// by the C++ side as base64 strings (app/report_page.cpp).

const TYPES = { f32: Float32Array, u32: Uint32Array, u8: Uint8Array };

// base64 text -> bytes: Uint8Array.fromBase64 where the browser has it
// (Chromium 140 on; several times faster on a page of 10^6 faces), else
// atob, which every browser and node >= 16 have.
export function base64ToBytes(text) {
  if (typeof Uint8Array.fromBase64 === 'function') return Uint8Array.fromBase64(text);
  const raw = atob(text);
  const bytes = new Uint8Array(raw.length);
  for (let i = 0; i < raw.length; ++i) bytes[i] = raw.charCodeAt(i);
  return bytes;
}

// {type: 'f32' | 'u32' | 'u8', count, offset, chars} -> the typed array
// whose base64 is blobs.substring(offset, offset + chars) (the page's
// <script id="delmesh-blobs">), or {type, count, data: base64}; null for a
// missing array. Throws when the byte length disagrees with the count, so
// that a truncated page fails loudly instead of drawing garbage.
export function decodeArray(encoded, blobs = '') {
  if (encoded === null || encoded === undefined) return null;
  const Type = TYPES[encoded.type];
  if (!Type) throw new Error(`unknown array type '${encoded.type}'`);
  let text = encoded.data;
  if (typeof text !== 'string') {
    if (encoded.offset + encoded.chars > blobs.length)
      throw new Error(`array of ${encoded.count} ${encoded.type} runs past the page's data`);
    text = blobs.substring(encoded.offset, encoded.offset + encoded.chars);
  }
  const bytes = base64ToBytes(text);
  if (bytes.length !== encoded.count * Type.BYTES_PER_ELEMENT)
    throw new Error(`array of ${encoded.count} ${encoded.type} has ${bytes.length} bytes`);
  // A fresh buffer is aligned for any element type.
  return new Type(bytes.buffer, 0, encoded.count);
}

// The output's positions: the input's first `shared` vertices, then its own.
export function sharedPositions(inputPositions, shared, own) {
  const out = new Float32Array(3 * shared + own.length);
  out.set(inputPositions.subarray(0, 3 * shared));
  out.set(own, 3 * shared);
  return out;
}

// The output's triangles from the input's and a patch: the first
// min(faces, input faces) faces as in the input except `changed` (face
// indices) with `changedTriangles`, then the `appended` faces.
export function patchTriangles(inputTriangles, { faces, changed, changedTriangles, appended }) {
  const out = new Uint32Array(3 * faces);
  const common = Math.min(faces, inputTriangles.length / 3);
  out.set(inputTriangles.subarray(0, 3 * common));
  changed.forEach((f, i) => {
    if (f >= common) throw new Error(`patched face ${f} is past the ${common} common faces`);
    out.set(changedTriangles.subarray(3 * i, 3 * i + 3), 3 * f);
  });
  if (3 * common + appended.length !== out.length)
    throw new Error(`the patch gives ${common + appended.length / 3} faces, not ${faces}`);
  out.set(appended, 3 * common);
  return out;
}
