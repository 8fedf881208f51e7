// Whether the page's WebGL renderers antialias. Multisampling is cheap on a
// GPU but not in software (SwiftShader, the headless case, and machines
// without a GPU): on a 10^6-face planar-random report it took the first
// frame from 3 s to 10 s, and where the elements drawn outnumber the pixels
// it changes little that one can see (docs/design.md, "The report page").
export const ANTIALIAS_BUDGET = 1000000;

// The triangles and segments the page draws, over both sides.
export function drawnElements(meshes) {
  let n = 0;
  for (const mesh of Object.values(meshes)) {
    n += mesh.shown_faces ?? 0;
    for (const key of ['nld', 'folded', 'voronoi']) n += (mesh[key]?.count ?? 0) / 6;
  }
  return n;
}

export function antialiasFor(meshes) {
  return drawnElements(meshes) <= ANTIALIAS_BUDGET;
}
