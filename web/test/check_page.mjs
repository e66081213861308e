// Loads `facet view` pages in one headless Chromium, each in a fresh tab: waits for
// window.facetReady, takes a screenshot of the canvas and checks it (the browser test of
// tests/view/browser_test.cpp and the benchmark bench/view_page.cpp):
//   node check_page.mjs PAGE.html SHOT.png [--layers N] [--legend] [--figures] [--series] [-- PAGE SHOT ...]
// Prints one JSON line per page: {ok, page, problems[], colours, ready_ms, load_ms, timing, ...}.
// Exit 0 when every check of every page passed, 1 when one failed, 2 when the browser could not run.
import puppeteer from 'puppeteer-core';
import { existsSync, readFileSync, readdirSync } from 'node:fs';
import { resolve } from 'node:path';

const jobs = [[]];
for (const a of process.argv.slice(2)) {
  if (a === '--') jobs.push([]);
  else jobs[jobs.length - 1].push(a);
}
const browserPath = process.env.FACET_CHROMIUM || ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find(existsSync);
if (jobs.some((j) => j.length < 2)) {
  console.error('usage: check_page.mjs PAGE SHOT [--layers N] [--legend] [--figures] [--series] [-- PAGE SHOT ...]');
  process.exit(2);
}
if (!browserPath) { console.log(JSON.stringify({ ok: false, skipped: 'no chromium found' })); process.exit(2); }

let browser;
try {
  browser = await puppeteer.launch({
    executablePath: browserPath, headless: true,
    args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--window-size=1200,800'],
  });
} catch (e) {
  console.log(JSON.stringify({ ok: false, skipped: 'chromium did not start: ' + e.message }));
  process.exit(2);
}

/// CPU time (user + system, ms) of the browser's processes alive now (Linux /proc; 0 elsewhere).
function browserCpuMs() {
  const root = browser.process() ? browser.process().pid : -1;
  const stats = new Map();
  let ticks = 0;
  try {
    for (const d of readdirSync('/proc')) {
      if (!/^[0-9]+$/.test(d)) continue;
      try {
        const f = readFileSync(`/proc/${d}/stat`, 'utf8').split(') ')[1].split(' ');
        stats.set(Number(d), { ppid: Number(f[1]), cpu: Number(f[11]) + Number(f[12]) });
      } catch { /* gone */ }
    }
  } catch { return 0; }
  const inTree = (pid) => { for (let p = pid, k = 0; p > 1 && k < 64; p = (stats.get(p) || {}).ppid, ++k) if (p === root) return true; return false; };
  for (const [pid, s] of stats) if (inTree(pid)) ticks += s.cpu;
  return ticks * 10;  // USER_HZ = 100
}

/// Distinct colours (5 bits per channel) of the WebGL canvas (its drawing buffer is kept) and
/// the fraction of pixels other than the most common; the side panel is not counted.
async function pixelFacts(tab) {
  return tab.evaluate(() => {
    const view = document.getElementById('view');
    if (!view || !view.width || !view.height) return { distinct: 0, non_background: 0 };
    const c = document.createElement('canvas');
    c.width = view.width; c.height = view.height;
    const g = c.getContext('2d', { willReadFrequently: true });
    g.drawImage(view, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const seen = new Map();
    for (let i = 0; i < d.length; i += 4) {
      const k = ((d[i] >> 3) << 10) | ((d[i + 1] >> 3) << 5) | (d[i + 2] >> 3);
      seen.set(k, (seen.get(k) || 0) + 1);
    }
    let background = 0;
    for (const n of seen.values()) background = Math.max(background, n);
    return { distinct: seen.size, non_background: 1 - background / (d.length / 4) };
  });
}

// One tab for every page (a new tab costs a renderer process); its listeners report into the
// current page's problems.
let problems = [];
const tab = await browser.newPage();
await tab.setViewport({ width: 1200, height: 800 });
tab.on('console', (m) => { if (m.type() === 'error') problems.push('console error: ' + m.text()); });
tab.on('pageerror', (e) => problems.push('page error: ' + e.message));
tab.on('requestfailed', (r) => problems.push('request failed: ' + r.url().slice(0, 80)));

async function check([page, shot, ...args]) {
  const flag = (name) => args.includes(name);
  const value = (name) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : undefined; };
  problems = [];
  const cpu0 = browserCpuMs();
  const t0 = Date.now();
  await tab.goto('file://' + resolve(page), { waitUntil: 'load', timeout: 60000 });
  let ready = true;
  try { await tab.waitForFunction('window.facetReady === true', { timeout: 60000 }); } catch { ready = false; }
  const readyMs = Date.now() - t0;
  const cpuReadyMs = browserCpuMs() - cpu0;  // the browser's CPU time until the page was ready
  const metrics = await tab.metrics();
  if (!ready) problems.push('window.facetReady never became true');
  const facts = await tab.evaluate(() => {
    const nav = performance.getEntriesByType('navigation')[0];
    return {
      load_ms: nav ? nav.loadEventEnd - nav.startTime : -1,
      response_end_ms: nav ? nav.responseEnd - nav.startTime : -1,
      timing: window.facetTiming,
      layers: document.querySelectorAll('.layer-row').length,
      legends: document.querySelectorAll('#legends .legend').length,
      legend_text: Array.from(document.querySelectorAll('#legends .legend')).map((e) => e.textContent).join(' | '),
      figures: document.querySelectorAll('table.figures td').length / 2,
      series: document.querySelectorAll('#plot svg polyline').length,
      external: Array.from(document.querySelectorAll('script[src],link[href],img[src]')).length,
    };
  });
  // Pixels of the WebGL canvas alone (the side panel is not counted).
  const t1 = Date.now();
  const canvas = await tab.$('#view');
  const png = canvas ? await canvas.screenshot({ path: shot, optimizeForSpeed: true }) : null;
  if (!png) problems.push('no canvas');
  const t2 = Date.now();
  const colours = await pixelFacts(tab);
  const checkMs = [Date.now() - t2, t2 - t1];
  const cpuMs = browserCpuMs() - cpu0;  // loading, drawing and the checks' screenshot
  const result = { ok: false, page, problems, ready_ms: readyMs, ...facts, colours: colours.distinct,
    non_background_fraction: colours.non_background, browser_cpu_ms: cpuMs,
    browser_cpu_ready_ms: cpuReadyMs, pixels_ms: checkMs[0], shot_ms: checkMs[1], renderer_task_ms: Math.round(1000 * metrics.TaskDuration) };
  const minLayers = Number(value('--layers') || 1);
  if (facts.layers < minLayers) problems.push(`${facts.layers} layers, expected ${minLayers}`);
  if (colours.distinct < 32) problems.push(`blank canvas: ${colours.distinct} distinct colours`);
  if (colours.non_background < 0.01) problems.push(`blank canvas: ${(100 * colours.non_background).toFixed(2)} % drawn`);
  if (flag('--legend') && facts.legends < 1) problems.push('no legend');
  if (flag('--figures') && facts.figures < 3) problems.push('no figures table');
  if (flag('--series') && facts.series < 1) problems.push('no plot');
  if (facts.external > 0) problems.push(`${facts.external} external resources`);
  result.ok = problems.length === 0;
  return result;
}

const tStart = Date.now();
let ok = true;
for (const job of jobs) {
  let result;
  try { result = await check(job); } catch (e) { result = { ok: false, page: job[0], problems: ['page could not be checked: ' + e.message] }; }
  ok = ok && result.ok;
  console.log(JSON.stringify(result));
}
console.error(`check_page: ${jobs.length} pages in ${Date.now() - tStart} ms after the launch, browser CPU ${browserCpuMs()} ms`);
await browser.close();
process.exit(ok ? 0 : 1);
