// three.js objects for the scene's layers: a mesh as one triangle draw with per-face colours and
// its polygon edges as one LineSegments, struts as instanced cylinders and balls as instanced
// spheres (as one LineSegments and one Points object when there are many), each coloured per
// element by a field. Everything is built from typed arrays in flat
// loops (no per-face JS objects).
import * as THREE from 'three';
import { fieldColorFn, valueRange } from './colormap.js';

/// Builds the object of a layer; `layer.pickable`, `layer.elementOf(hit)` and
/// `layer.recolor(field)` are set.
export function buildLayer(layer, defaultRadius) {
  if (layer.type === 'mesh') return buildMesh(layer);
  if (layer.type === 'struts') return buildStruts(layer, defaultRadius);
  if (layer.type === 'balls') return buildBalls(layer, defaultRadius);
  throw new Error('facet view: unknown layer type ' + layer.type);
}

export function fieldRange(field) {
  if (!field.range) field.range = field.scale === 'category' ? [0, 1] : valueRange(field.values, field.scale === 'log');
  return field.range;
}

const LUT_SIZE = 1024;

/// Per-element colours as bytes (rgb): continuous fields through a table of the colour map,
/// categories once per id.
function elementColors(layer, count, field) {
  const colors = new Uint8Array(3 * count);
  const byte = (x) => Math.round(255 * Math.min(1, Math.max(0, x)));
  if (!field) {
    const base = (layer.color || [0.8, 0.8, 0.8]).map(byte);
    for (let i = 0; i < 3 * count; i += 3) { colors[i] = base[0]; colors[i + 1] = base[1]; colors[i + 2] = base[2]; }
    return colors;
  }
  const fn = fieldColorFn(field, fieldRange(field));
  const V = field.values;
  if (field.scale === 'category') {
    const seen = new Map();
    for (let i = 0; i < count; ++i) {
      const v = V[i];
      let c = seen.get(v);
      if (c === undefined) { c = fn(v).map(byte); seen.set(v, c); }
      colors[3 * i] = c[0]; colors[3 * i + 1] = c[1]; colors[3 * i + 2] = c[2];
    }
    return colors;
  }
  // Continuous: the map's position of each value, then the table.
  const log = field.scale === 'log', range = fieldRange(field);
  const a = log ? Math.log10(range[0]) : range[0], b = log ? Math.log10(range[1]) : range[1];
  const scale = (LUT_SIZE - 1) / (b - a || 1);
  const lut = new Uint8Array(3 * LUT_SIZE);
  for (let k = 0; k < LUT_SIZE; ++k) {
    const c = fn(log ? Math.pow(10, a + k / scale) : a + k / scale);
    lut[3 * k] = byte(c[0]); lut[3 * k + 1] = byte(c[1]); lut[3 * k + 2] = byte(c[2]);
  }
  const nan = fn(NaN).map(byte);
  for (let i = 0; i < count; ++i) {
    const v = V[i];
    let c = nan, o = 0;
    if (Number.isFinite(v)) {
      const x = log ? (v > 0 ? Math.log10(v) : a) : v;
      c = lut;
      o = 3 * Math.min(LUT_SIZE - 1, Math.max(0, Math.round((x - a) * scale)));
    }
    colors[3 * i] = c[o]; colors[3 * i + 1] = c[o + 1]; colors[3 * i + 2] = c[o + 2];
  }
  return colors;
}

/// Faces in their colours under a light from the viewer's side, both sides lit alike: a small
/// shader (software WebGL compiles it in a fraction of MeshLambertMaterial's time), and the
/// colours come out as the legend shows them.
function faceMaterial(opacity) {
  return new THREE.ShaderMaterial({
    vertexColors: true, side: THREE.DoubleSide, transparent: opacity < 1,
    polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    uniforms: { opacity: { value: opacity } },
    vertexShader: `varying vec3 vColor; varying vec3 vNormal;
      void main() {
        vColor = color; vNormal = normalMatrix * normal;
        gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
      }`,
    fragmentShader: `uniform float opacity; varying vec3 vColor; varying vec3 vNormal;
      void main() {
        float d = abs(dot(normalize(vNormal), vec3(0.27, 0.36, 0.89)));
        gl_FragColor = vec4(vColor * (0.42 + 0.58 * d), opacity);
      }`,
  });
}

function buildMesh(layer) {
  const P = layer.positions, T = layer.triangles, tf = layer.triangle_face;
  const nt = T.length / 3;
  // Unshared corners (flat per-face colours), with the triangles' normals.
  const pos = new Float32Array(9 * nt), nrm = new Float32Array(9 * nt);
  for (let t = 0; t < nt; ++t) {
    const a = 3 * T[3 * t], b = 3 * T[3 * t + 1], c = 3 * T[3 * t + 2], o = 9 * t;
    const ax = P[a], ay = P[a + 1], az = P[a + 2];
    const bx = P[b], by = P[b + 1], bz = P[b + 2];
    const cx = P[c], cy = P[c + 1], cz = P[c + 2];
    pos[o] = ax; pos[o + 1] = ay; pos[o + 2] = az;
    pos[o + 3] = bx; pos[o + 4] = by; pos[o + 5] = bz;
    pos[o + 6] = cx; pos[o + 7] = cy; pos[o + 8] = cz;
    const ux = bx - ax, uy = by - ay, uz = bz - az, vx = cx - ax, vy = cy - ay, vz = cz - az;
    let nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const len = Math.hypot(nx, ny, nz) || 1;
    nx /= len; ny /= len; nz /= len;
    nrm[o] = nrm[o + 3] = nrm[o + 6] = nx;
    nrm[o + 1] = nrm[o + 4] = nrm[o + 7] = ny;
    nrm[o + 2] = nrm[o + 5] = nrm[o + 8] = nz;
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  geometry.setAttribute('normal', new THREE.BufferAttribute(nrm, 3));
  const color = new THREE.BufferAttribute(new Uint8Array(9 * nt), 3, true);
  geometry.setAttribute('color', color);
  const material = faceMaterial(layer.role === 'input' ? 0.55 : 1);
  const mesh = new THREE.Mesh(geometry, material);
  const group = new THREE.Group();
  group.add(mesh);
  const edges = layer.edges;
  if (edges && edges.length) {
    const eg = new THREE.BufferGeometry();
    eg.setAttribute('position', new THREE.BufferAttribute(P, 3));
    eg.setIndex(new THREE.BufferAttribute(edges, 1));
    layer.edgeLines = new THREE.LineSegments(eg, new THREE.LineBasicMaterial({
      color: 0x202020, transparent: true, opacity: 0.45 }));
    group.add(layer.edgeLines);
  }
  layer.pickable = mesh;
  layer.elementOf = (hit) => tf[hit.faceIndex];
  layer.recolor = (field) => {
    const fc = elementColors(layer, layer.face_count, field);
    const a = color.array;
    for (let t = 0; t < nt; ++t) {
      const f = 3 * tf[t], r = fc[f], g = fc[f + 1], b = fc[f + 2], o = 9 * t;
      a[o] = a[o + 3] = a[o + 6] = r;
      a[o + 1] = a[o + 4] = a[o + 7] = g;
      a[o + 2] = a[o + 5] = a[o + 8] = b;
    }
    color.needsUpdate = true;
  };
  return group;
}

function instanced(layer, geometry, count, place) {
  const material = new THREE.MeshLambertMaterial({ color: 0xffffff });
  const mesh = new THREE.InstancedMesh(geometry, material, Math.max(1, count));
  mesh.count = count;
  const m = new THREE.Matrix4();
  for (let i = 0; i < count; ++i) { place(i, m); mesh.setMatrixAt(i, m); }
  mesh.instanceMatrix.needsUpdate = true;
  mesh.computeBoundingSphere();
  layer.pickable = mesh;
  layer.elementOf = (hit) => hit.instanceId;
  layer.recolor = (field) => {
    const c = elementColors(layer, count, field);
    const col = new THREE.Color();
    for (let i = 0; i < count; ++i) mesh.setColorAt(i, col.setRGB(c[3 * i] / 255, c[3 * i + 1] / 255, c[3 * i + 2] / 255));
    if (mesh.instanceColor) mesh.instanceColor.needsUpdate = true;
  };
  return mesh;
}

/// Above this many struts or balls a layer is drawn as lines or points: software WebGL draws
/// instanced cylinders slowly (30k struts: seconds a frame).
export const INSTANCED_MAX = 5000;

/// Struts as one LineSegments, two corners of their own per strut (its colour).
function strutLines(layer, n) {
  const P = layer.positions, S = layer.segments;
  const pos = new Float32Array(6 * n);
  for (let i = 0; i < n; ++i) {
    const a = 3 * S[2 * i], b = 3 * S[2 * i + 1], o = 6 * i;
    pos[o] = P[a]; pos[o + 1] = P[a + 1]; pos[o + 2] = P[a + 2];
    pos[o + 3] = P[b]; pos[o + 4] = P[b + 1]; pos[o + 5] = P[b + 2];
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  const color = new THREE.BufferAttribute(new Uint8Array(6 * n), 3, true);
  geometry.setAttribute('color', color);
  const lines = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ vertexColors: true }));
  layer.pickable = lines;
  layer.elementOf = (hit) => Math.floor(hit.index / 2);
  layer.recolor = (field) => {
    const c = elementColors(layer, n, field), a = color.array;
    for (let i = 0; i < n; ++i)
      for (let k = 0; k < 3; ++k) a[6 * i + k] = a[6 * i + 3 + k] = c[3 * i + k];
    color.needsUpdate = true;
  };
  return lines;
}

/// Balls as one Points object (a few pixels each).
function ballPoints(layer, n) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(layer.positions, 3));
  const color = new THREE.BufferAttribute(new Uint8Array(3 * n), 3, true);
  geometry.setAttribute('color', color);
  const points = new THREE.Points(geometry, new THREE.PointsMaterial({ vertexColors: true, size: 4, sizeAttenuation: false }));
  layer.pickable = points;
  layer.elementOf = (hit) => hit.index;
  layer.recolor = (field) => {
    color.array.set(elementColors(layer, n, field));
    color.needsUpdate = true;
  };
  return points;
}

function buildStruts(layer, defaultRadius) {
  const P = layer.positions, S = layer.segments, n = S.length / 2;
  if (n > INSTANCED_MAX) return strutLines(layer, n);
  const r = layer.radius || defaultRadius;
  const a = new THREE.Vector3(), b = new THREE.Vector3(), d = new THREE.Vector3();
  const up = new THREE.Vector3(0, 1, 0), q = new THREE.Quaternion(), s = new THREE.Vector3();
  return instanced(layer, new THREE.CylinderGeometry(1, 1, 1, 8, 1, true), n, (i, m) => {
    a.fromArray(P, 3 * S[2 * i]); b.fromArray(P, 3 * S[2 * i + 1]);
    d.subVectors(b, a);
    const len = d.length();
    q.setFromUnitVectors(up, len > 0 ? d.divideScalar(len) : up);
    m.compose(a.add(b).multiplyScalar(0.5), q, s.set(r, len, r));
  });
}

function buildBalls(layer, defaultRadius) {
  const P = layer.positions, n = P.length / 3;
  if (n > INSTANCED_MAX) return ballPoints(layer, n);
  const r = layer.radius || 2.2 * defaultRadius;
  const p = new THREE.Vector3(), q = new THREE.Quaternion(), s = new THREE.Vector3(r, r, r);
  return instanced(layer, new THREE.IcosahedronGeometry(1, 1), n, (i, m) => {
    m.compose(p.fromArray(P, 3 * i), q, s);
  });
}
