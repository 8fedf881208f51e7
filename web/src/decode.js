// Decoding of the report's binary arrays: little-endian typed arrays written
// by the C++ side as base64 strings (app/report_page.cpp).

const TYPES = { f32: Float32Array, u32: Uint32Array, u8: Uint8Array };

// base64 text -> bytes. atob exists in every browser and in node >= 16.
export function base64ToBytes(text) {
  const raw = atob(text);
  const bytes = new Uint8Array(raw.length);
  for (let i = 0; i < raw.length; ++i) bytes[i] = raw.charCodeAt(i);
  return bytes;
}

// {type: 'f32' | 'u32' | 'u8', count, data: base64} -> the typed array, or
// null for a missing array. Throws when the byte length disagrees with the
// count, so that a truncated page fails loudly instead of drawing garbage.
export function decodeArray(encoded) {
  if (encoded === null || encoded === undefined) return null;
  const Type = TYPES[encoded.type];
  if (!Type) throw new Error(`unknown array type '${encoded.type}'`);
  const bytes = base64ToBytes(encoded.data);
  if (bytes.length !== encoded.count * Type.BYTES_PER_ELEMENT)
    throw new Error(`array of ${encoded.count} ${encoded.type} has ${bytes.length} bytes`);
  // A fresh buffer is aligned for any element type.
  return new Type(bytes.buffer, 0, encoded.count);
}
