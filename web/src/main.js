// The page of `facet view`: reads the inlined scene, draws its layers with three.js, and builds
// the panels: layers (input/output toggle, colour field per layer), legends with their ranges,
// the report's key figures, a plot of a report series, the picked element, a screenshot button.
// When the first frame is drawn, window.facetReady is true (the browser test waits for it).
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { readScene } from './scene.js';
import { buildLayer, fieldRange, INSTANCED_MAX } from './layers.js';
import { cssColor, formatNumber, viridis, categoryColor } from './colormap.js';
import { plotSeries } from './plot.js';
import { STYLE } from './style.js';

/// Triangles drawn at first above which the page draws without multisampling and edges.
const LARGE_SCENE = 60000;

function h(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

function elementCount(layer) {
  if (layer.type === 'mesh') return layer.face_count;
  if (layer.type === 'struts') return layer.segments.length / 2;
  return layer.positions.length / 3;
}

function bounds(layers) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (const l of layers) {
    const P = l.positions;
    for (let i = 0; i + 2 < P.length; i += 3)
      for (let k = 0; k < 3; ++k) {
        const x = P[i + k];
        if (x < lo[k]) lo[k] = x;
        if (x > hi[k]) hi[k] = x;
      }
  }
  const box = new THREE.Box3(new THREE.Vector3(...lo), new THREE.Vector3(...hi));
  if (box.isEmpty()) box.set(new THREE.Vector3(-1, -1, -1), new THREE.Vector3(1, 1, 1));
  return box;
}

function legend(layer, field, onRange) {
  const box = h('div', { class: 'legend', 'data-field': field.name });
  box.append(h('div', { class: 'legend-title' }, `${layer.name}: ${field.name}` + (field.unit ? ` (${field.unit})` : '')));
  if (field.scale === 'category') {
    // The ids that occur, in order (at most 24 listed).
    const cats = field.categories || [];
    const present = new Set();
    for (const v of field.values) if (Number.isFinite(v) && v >= 0) present.add(Math.round(v));
    const ids = Array.from(present).sort((a, b) => a - b);
    const list = h('div', { class: 'swatches' });
    for (const k of ids.slice(0, 24)) {
      const c = cats[k] && cats[k].color ? cats[k].color : categoryColor(k);
      list.append(h('span', { class: 'swatch' }, h('i', { style: `background:${cssColor(c)}` }),
        cats[k] ? cats[k].name : String(k)));
    }
    if (ids.length > 24) list.append(h('span', { class: 'swatch' }, `... ${ids.length} ids, up to ${ids[ids.length - 1]}`));
    box.append(list);
    return box;
  }
  const stops = [];
  for (let i = 0; i <= 10; ++i) stops.push(cssColor(viridis(i / 10)));
  box.append(h('div', { class: 'ramp', style: `background:linear-gradient(to right,${stops.join(',')})` }));
  const range = fieldRange(field);
  const lo = h('input', { type: 'text', class: 'range-min', value: formatNumber(range[0]) });
  const hi = h('input', { type: 'text', class: 'range-max', value: formatNumber(range[1]) });
  const apply = () => {
    const a = parseFloat(lo.value), b = parseFloat(hi.value);
    const ok = Number.isFinite(a) && Number.isFinite(b) && a < b && (field.scale !== 'log' || a > 0);
    if (ok) { field.range = [a, b]; onRange(); }
  };
  lo.addEventListener('change', apply);
  hi.addEventListener('change', apply);
  box.append(h('div', { class: 'range' }, lo, h('span', {}, field.scale === 'log' ? 'log scale' : 'linear'), hi));
  return box;
}

function figuresTable(figures) {
  const table = h('table', { class: 'figures' });
  let section = null;
  for (const [sec, key, value] of figures) {
    if (sec !== section) {
      table.append(h('tr', {}, h('th', { colspan: 2 }, sec)));
      section = sec;
    }
    table.append(h('tr', {}, h('td', {}, key), h('td', {}, formatNumber(value))));
  }
  return table;
}

/// Picking: a click (not a drag) names the nearest element under the cursor and its values.
function installPicking(canvas, camera, scene, pick, pickTolerance) {
  const ray = new THREE.Raycaster();
  ray.params.Line.threshold = ray.params.Points.threshold = pickTolerance;  // struts/balls as lines/points
  let down = null;
  canvas.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
  canvas.addEventListener('pointerup', (e) => {
    if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
    const r = canvas.getBoundingClientRect();
    ray.setFromCamera(new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1), camera);
    const visible = scene.layers.filter((l) => l.object.visible);
    const hits = ray.intersectObjects(visible.map((l) => l.pickable), false);
    if (!hits.length) { pick.textContent = 'nothing here'; return; }
    const layer = visible.find((l) => l.pickable === hits[0].object);
    const id = layer.elementOf(hits[0]);
    const noun = layer.type === 'mesh' ? 'face' : layer.type === 'struts' ? 'strut' : 'ball';
    const lines = [`${layer.name}: ${noun} ${id}`];
    for (const f of layer.fields || []) {
      const v = f.values[id];
      const cat = f.scale === 'category' && f.categories && f.categories[v] ? ` (${f.categories[v].name})` : '';
      lines.push(`${f.name} = ${formatNumber(v)}${cat}`);
    }
    pick.textContent = lines.join('\n');
    pick.dataset.element = String(id);
  });
}

/// Renderer, world, camera and controls framing the scene. Large scenes: no multisampling
/// (software WebGL draws 100k faces 4 times slower with it) and no polygon edges at first
/// (denser than the pixels; the "edges" box shows them).
function createView(canvas, scene) {
  const shown = scene.layers.filter((l) => l.visible !== false);
  const triangles = shown.reduce((n, l) => n + (l.triangles ? l.triangles.length / 3 : 0) +
    (l.type === 'struts' ? 16 * Math.min(elementCount(l), INSTANCED_MAX) : l.type === 'balls' ? 80 * Math.min(elementCount(l), INSTANCED_MAX) : 0), 0);
  const large = triangles > LARGE_SCENE;
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: !large, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xf4f4f2);
  const world = new THREE.Scene();
  const box = bounds(scene.layers);
  const center = box.getCenter(new THREE.Vector3());
  const diag = box.getSize(new THREE.Vector3()).length() || 1;
  const camera = new THREE.PerspectiveCamera(35, 1, diag / 1000, diag * 20);
  camera.position.copy(center).add(new THREE.Vector3(0.6, -1.1, 0.8).normalize().multiplyScalar(1.9 * diag));
  camera.up.set(0, 0, 1);
  const controls = new OrbitControls(camera, canvas);
  controls.target.copy(center);
  controls.update();
  controls.saveState();
  world.add(new THREE.HemisphereLight(0xffffff, 0x606060, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.4);
  sun.position.set(0.3, 0.4, 1);
  camera.add(sun);
  world.add(camera);
  return { renderer, world, camera, controls, diag, large };
}

function main() {
  const marks = { start: performance.now() };
  const scene = readScene();
  marks.decoded = performance.now();
  document.head.append(h('style', {}, STYLE));
  const canvas = h('canvas', { id: 'view' });
  const side = h('div', { id: 'side' });
  const pick = h('div', { id: 'pick' }, 'Click a face, strut or ball for its id and values.');
  document.body.append(h('div', { id: 'app' }, h('div', { id: 'stage' }, canvas, pick), side));

  const { renderer, world, camera, controls, diag, large } = createView(canvas, scene);

  let frame = 0;
  const render = () => {
    const w = canvas.clientWidth, hgt = canvas.clientHeight;
    if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(hgt * renderer.getPixelRatio())) {
      renderer.setSize(w, hgt, false);
      camera.aspect = w / Math.max(1, hgt);
      camera.updateProjectionMatrix();
    }
    renderer.render(world, camera);
    ++frame;
  };
  const requestRender = () => requestAnimationFrame(render);
  controls.addEventListener('change', requestRender);
  window.addEventListener('resize', requestRender);

  // Layers.
  const legends = h('div', { id: 'legends' });
  const refreshLegends = () => {
    legends.textContent = '';
    for (const l of scene.layers)
      if (l.object.visible && l.active) legends.append(legend(l, l.active, () => { l.recolor(l.active); requestRender(); }));
  };
  const layerRows = h('div', { id: 'layers' });
  const checks = [];
  const radius = diag / 400;
  // A layer's geometry is built when it is first shown (hidden input layers cost nothing).
  const edgesBox = h('input', { type: 'checkbox', id: 'edges' });
  edgesBox.checked = !large;
  const show = (l, visible) => {
    if (visible && !l.recolor) {
      l.object.add(buildLayer(l, radius));
      l.recolor(l.active);
      if (l.edgeLines) l.edgeLines.visible = edgesBox.checked;
    }
    l.object.visible = visible;
  };
  edgesBox.addEventListener('change', () => {
    for (const l of scene.layers) if (l.edgeLines) l.edgeLines.visible = edgesBox.checked;
    requestRender();
  });
  for (const l of scene.layers) {
    l.object = new THREE.Group();
    world.add(l.object);
    l.active = (l.fields || []).find((f) => f.name === l.default_field) || (l.fields || [])[0] || null;
    show(l, l.visible !== false);
    const check = h('input', { type: 'checkbox', class: 'layer-visible' });
    check.checked = l.object.visible;
    check.addEventListener('change', () => { show(l, check.checked); refreshLegends(); requestRender(); });
    checks.push([l, check]);
    const select = h('select', { class: 'layer-field' }, h('option', { value: '' }, 'plain'));
    for (const f of l.fields || []) select.append(h('option', { value: f.name }, f.name));
    select.value = l.active ? l.active.name : '';
    select.addEventListener('change', () => {
      l.active = (l.fields || []).find((f) => f.name === select.value) || null;
      if (l.recolor) l.recolor(l.active);
      refreshLegends(); requestRender();
    });
    layerRows.append(h('div', { class: 'layer-row' }, h('label', {}, check, ` ${l.name} `),
      h('span', { class: 'count' }, `${elementCount(l)} ${l.type === 'mesh' ? 'faces' : l.type}`), select));
  }
  const swap = () => {
    const showInput = checks.some(([l, c]) => l.role !== 'input' && c.checked);
    for (const [l, c] of checks) if (l.role === 'input' || l.role === 'output') { c.checked = (l.role === 'input') === showInput; show(l, c.checked); }
    refreshLegends(); requestRender();
  };
  const hasInput = scene.layers.some((l) => l.role === 'input');
  const buttons = h('div', { class: 'buttons' });
  if (hasInput) buttons.append(h('button', { id: 'swap', onclick: swap }, 'input / output'));
  const shot = h('a', { id: 'screenshot-link', download: (scene.title || 'facet') + '.png' });
  buttons.append(h('button', { id: 'screenshot', onclick: () => { render(); shot.href = canvas.toDataURL('image/png'); shot.click(); } }, 'screenshot'), shot);
  buttons.append(h('label', { class: 'edges' }, edgesBox, ' edges'));
  buttons.append(h('button', { id: 'reset', onclick: () => { controls.reset(); requestRender(); } }, 'reset view'));

  side.append(h('h1', {}, scene.title || 'facet'), h('div', { class: 'subtitle' }, scene.subtitle || ''),
    buttons, h('h2', {}, 'Layers'), layerRows, h('h2', {}, 'Colour'), legends);
  refreshLegends();

  // Report: key figures and series.
  if (scene.series && scene.series.length) {
    const plot = h('div', { id: 'plot' });
    const sel = h('select', { id: 'series' });
    scene.series.forEach((s, i) => sel.append(h('option', { value: i }, s.name)));
    sel.addEventListener('change', () => plotSeries(plot, scene.series[sel.value]));
    side.append(h('h2', {}, 'Series'), sel, plot);
    plotSeries(plot, scene.series[0]);
  }
  if (scene.figures && scene.figures.length) side.append(h('h2', {}, 'Figures'), figuresTable(scene.figures));

  installPicking(canvas, camera, scene, pick, diag / 300);

  marks.built = performance.now();
  render();
  // The frame is drawn when one of its pixels can be read back (WebGL works asynchronously).
  const gl = renderer.getContext();
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
  marks.drawn = performance.now();
  window.facetTiming = marks;
  window.facetRender = render;
  window.facetFrames = () => frame;
  window.facetReady = true;
  document.documentElement.dataset.ready = 'true';
}

try {
  main();
} catch (e) {
  document.body.append(String(e && e.message ? e.message : e));
  throw e;
}
