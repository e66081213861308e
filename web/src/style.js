// The page's style sheet (the page is one file: the style travels in the bundle).
export const STYLE = `
html, body { margin: 0; height: 100%; font: 13px/1.35 system-ui, sans-serif; color: #222; }
#app { display: flex; height: 100vh; }
#stage { position: relative; flex: 1; min-width: 0; }
#view { width: 100%; height: 100%; display: block; }
#pick { position: absolute; left: 8px; bottom: 8px; background: rgba(255,255,255,.88); padding: 4px 8px;
  border-radius: 4px; white-space: pre; font-family: ui-monospace, monospace; font-size: 12px; }
#side { width: 330px; overflow-y: auto; padding: 8px 12px; background: #fafafa; border-left: 1px solid #ccc; }
h1 { font-size: 16px; margin: 4px 0; word-break: break-all; }
h2 { font-size: 13px; margin: 12px 0 4px; border-bottom: 1px solid #ddd; }
.subtitle { color: #666; word-break: break-all; }
.buttons button { margin: 6px 4px 0 0; }
.buttons label.edges { margin: 6px 6px 0 0; white-space: nowrap; }
.layer-row { margin: 3px 0; }
.layer-row .count { color: #777; margin-right: 6px; }
.legend { margin: 6px 0; }
.legend-title { font-weight: 600; }
.ramp { height: 12px; border: 1px solid #999; margin: 3px 0; }
.range { display: flex; justify-content: space-between; align-items: center; }
.range input { width: 80px; font-size: 12px; }
.swatches { display: flex; flex-wrap: wrap; gap: 2px 8px; }
.swatch i { display: inline-block; width: 10px; height: 10px; margin-right: 3px; border: 1px solid #777; }
table.figures { border-collapse: collapse; width: 100%; }
table.figures th { text-align: left; background: #eee; padding: 2px 4px; }
table.figures td { padding: 1px 4px; border-bottom: 1px solid #eee; word-break: break-all; }
table.figures td:last-child { text-align: right; font-family: ui-monospace, monospace; }
`;
