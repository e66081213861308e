// Decoding of the scene that src/view inlines into the page (see src/view/include/facet/view/scene.h
// for the schema): base64 arrays of little-endian float32 / uint32 / uint8 and of delta-coded
// index lists, decoded straight into typed arrays (the browser's Uint8Array.fromBase64 where it
// has one).

const DECODE = new Uint8Array(128);
'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/'.split('').forEach((c, i) => { DECODE[c.charCodeAt(0)] = i; });

/// Base64 to bytes without the intermediate binary string of atob (browsers without fromBase64).
function bytesJs(b64) {
  let n = b64.length;
  while (n > 0 && b64.charCodeAt(n - 1) === 61) --n;  // '='
  const out = new Uint8Array(Math.floor((n * 3) / 4));
  let o = 0, i = 0;
  for (; i + 3 < n; i += 4) {
    const x = (DECODE[b64.charCodeAt(i)] << 18) | (DECODE[b64.charCodeAt(i + 1)] << 12) |
      (DECODE[b64.charCodeAt(i + 2)] << 6) | DECODE[b64.charCodeAt(i + 3)];
    out[o++] = x >> 16; out[o++] = (x >> 8) & 255; out[o++] = x & 255;
  }
  if (n - i >= 2) {
    const x = (DECODE[b64.charCodeAt(i)] << 18) | (DECODE[b64.charCodeAt(i + 1)] << 12) |
      (n - i === 3 ? DECODE[b64.charCodeAt(i + 2)] << 6 : 0);
    out[o++] = x >> 16;
    if (n - i === 3) out[o++] = (x >> 8) & 255;
  }
  return out;
}

function bytes(b64) {
  b64 = b64 || '';
  return typeof Uint8Array.fromBase64 === 'function' ? Uint8Array.fromBase64(b64) : bytesJs(b64);
}

// The decoded bytes start at offset 0 of their own buffer, so the views are aligned.
export function f32(b64) {
  const b = bytes(b64);
  return new Float32Array(b.buffer, 0, b.length >> 2);
}

export function u32(b64) {
  const b = bytes(b64);
  return new Uint32Array(b.buffer, 0, b.length >> 2);
}

export function u8(b64) {
  return bytes(b64);
}

/// Index lists (triangles, struts): zigzag deltas of consecutive indices as LEB128 varints
/// (src/view/src/scene.cpp); one value ends at each byte below 128.
export function deltaVarints(b64) {
  const b = bytes(b64);
  let n = 0;
  for (let i = 0; i < b.length; ++i) if (b[i] < 128) ++n;
  const out = new Uint32Array(n);
  let previous = 0, o = 0, z = 0, scale = 1;
  for (let i = 0; i < b.length; ++i) {
    const x = b[i];
    if (x < 128) {
      z += x * scale;
      previous += z % 2 ? -(z + 1) / 2 : z / 2;
      out[o++] = previous;
      z = 0; scale = 1;
    } else {
      z += (x - 128) * scale;
      scale *= 128;
    }
  }
  return out;
}

/// Triangle -> face from the per-face triangle counts (triangles in face order).
function triangleFaces(counts, nt) {
  const tf = new Uint32Array(nt);
  let t = 0;
  for (let f = 0; f < counts.length; ++f) for (let k = counts[f]; k > 0; --k) tf[t++] = f;
  return tf;
}

/// The polygon edges drawn as lines: bit k of edge_mask[t] is the edge from corner k to k+1 of
/// triangle t (each edge once over the mesh, diagonals of the faces' triangulations left out).
function maskedEdges(T, mask) {
  let n = 0;
  for (let t = 0; t < mask.length; ++t) n += (mask[t] & 1) + ((mask[t] >> 1) & 1) + ((mask[t] >> 2) & 1);
  const edges = new Uint32Array(2 * n);
  let o = 0;
  for (let t = 0; t < mask.length; ++t) {
    const m = mask[t];
    if (!m) continue;
    const a = T[3 * t], b = T[3 * t + 1], c = T[3 * t + 2];
    if (m & 1) { edges[o++] = a; edges[o++] = b; }
    if (m & 2) { edges[o++] = b; edges[o++] = c; }
    if (m & 4) { edges[o++] = c; edges[o++] = a; }
  }
  return edges;
}

/// Reads the scene from <script id="facet-scene" type="application/json">. A mesh layer with
/// "topology_of": i shares the triangles, triangle faces and edges of layer i.
export function readScene() {
  const el = document.getElementById('facet-scene');
  if (!el) throw new Error('facet view: the page has no scene');
  const scene = JSON.parse(el.textContent);
  el.textContent = '';  // the text is no longer needed
  scene.layers.forEach((layer) => {
    layer.positions = f32(layer.positions);
    if (layer.topology_of !== undefined) {
      const src = scene.layers[layer.topology_of];
      layer.triangles = src.triangles;
      layer.triangle_face = src.triangle_face;
      layer.edges = src.edges;
    } else if (layer.triangles !== undefined) {
      layer.triangles = deltaVarints(layer.triangles);
      const nt = layer.triangles.length / 3;
      if (layer.triangle_face !== undefined) layer.triangle_face = u32(layer.triangle_face);
      else if (layer.face_triangles !== undefined) layer.triangle_face = triangleFaces(u8(layer.face_triangles), nt);
      layer.edges = layer.edge_mask !== undefined ? maskedEdges(layer.triangles, u8(layer.edge_mask)) : new Uint32Array(0);
    }
    delete layer.face_triangles;
    delete layer.edge_mask;
    if (layer.segments !== undefined) layer.segments = deltaVarints(layer.segments);
    for (const field of layer.fields || []) field.values = f32(field.values);
  });
  return scene;
}
