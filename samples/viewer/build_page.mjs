#!/usr/bin/env node
// Builds a self-contained viewer page that opens straight from disk (file://):
//   node samples/viewer/build_page.mjs --gltf FILE.gltf|.glb [--seat FILE.obj|.gltf|.glb] [--title TEXT] [--view side|front] --out DIR
// Writes DIR/index.html, DIR/viewer.js (the bundle from dist/) and DIR/scene.js, which holds
// all model data in window.ROAM_SCENE because the page may not fetch() local files.
import { copyFileSync, existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { basename, dirname, extname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const usage = 'usage: node build_page.mjs --gltf FILE.gltf|.glb [--seat FILE.obj|.gltf|.glb] [--title TEXT] [--view side|front] --out DIR';

function die(message) {
  console.error(`build_page: ${message}`);
  process.exit(1);
}

function parseArgs(argv) {
  const opts = {};
  for (let i = 0; i < argv.length; i++) {
    const key = argv[i].replace(/^--/, '');
    if (!['gltf', 'seat', 'title', 'view', 'out'].includes(key) || argv[i + 1] === undefined) die(usage);
    opts[key] = argv[++i];
  }
  if (!opts.gltf || !opts.out) die(usage);
  return opts;
}

// A .gltf's external buffers and images are inlined as data URIs, so the viewer never
// needs to load another file; buffers already embedded are left as they are.
function inlineGltf(file) {
  let json;
  try { json = JSON.parse(readFileSync(file, 'utf8')); } catch (e) { die(`${file}: not valid glTF JSON (${e.message})`); }
  for (const item of [...(json.buffers ?? []), ...(json.images ?? [])]) {
    if (!item.uri || item.uri.startsWith('data:')) continue;
    const path = join(dirname(file), decodeURIComponent(item.uri));
    if (!existsSync(path)) die(`${file}: referenced file ${item.uri} not found`);
    const mime = item.mimeType ?? 'application/octet-stream';
    item.uri = `data:${mime};base64,${readFileSync(path).toString('base64')}`;
  }
  return JSON.stringify(json);
}

function loadModel(file) {
  if (!existsSync(file)) die(`${file}: no such file`);
  const ext = extname(file).toLowerCase();
  if (ext === '.gltf') return { type: 'gltf', text: inlineGltf(file) };
  if (ext === '.glb') return { type: 'glb', base64: readFileSync(file).toString('base64') };
  if (ext === '.obj') return { type: 'obj', text: readFileSync(file, 'utf8') };
  die(`${file}: expected .gltf, .glb or .obj`);
}

const escapeHtml = (s) => s.replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

const page = (title) => `<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>${escapeHtml(title)}</title>
<style>
  html, body { margin: 0; height: 100%; overflow: hidden; background: #1d2127; color: #e6e9ee; font: 14px system-ui, sans-serif; }
  #view { position: absolute; inset: 0; }
  #hud { position: absolute; top: 10px; left: 12px; pointer-events: none; }
  #title { font-weight: 600; }
  #status[data-state="error"] { color: #ff7b72; }
  #bar { position: absolute; left: 0; right: 0; bottom: 0; display: flex; gap: 12px; align-items: center;
         padding: 8px 12px; background: rgba(0, 0, 0, 0.45); }
  #frame { flex: 1; }
  #frame-label { font-variant-numeric: tabular-nums; min-width: 17em; text-align: right; }
</style>
</head>
<body>
<div id="view"></div>
<div id="hud"><div id="title"></div><div id="status" data-state="loading">loading…</div></div>
<div id="bar">
  <button id="play" type="button">Pause</button>
  <input id="frame" type="range" min="0" max="0" step="1" value="0" aria-label="frame">
  <span id="frame-label"></span>
</div>
<script src="scene.js"></script>
<script src="viewer.js"></script>
</body>
</html>
`;

const opts = parseArgs(process.argv.slice(2));
const bundle = join(here, 'dist', 'viewer.js');
if (!existsSync(bundle)) die(`${bundle} is missing: run npm ci && npm run build in samples/viewer`);

const main = loadModel(opts.gltf);
if (main.type === 'obj') die(`${opts.gltf}: the character must be .gltf or .glb`);
const title = opts.title ?? basename(opts.gltf, extname(opts.gltf));
const scene = { title, ...(main.type === 'glb' ? { glb: main.base64 } : { gltf: main.text }) };
if (opts.seat) scene.seat = loadModel(opts.seat);
if (opts.view) {
  if (!['side', 'front'].includes(opts.view)) die(usage);
  scene.view = opts.view;
}

const out = resolve(opts.out);
mkdirSync(out, { recursive: true });
writeFileSync(join(out, 'index.html'), page(title));
copyFileSync(bundle, join(out, 'viewer.js'));
// JSON is valid JavaScript, so the glTF text travels as one string literal.
writeFileSync(join(out, 'scene.js'), `window.ROAM_SCENE = ${JSON.stringify(scene)};\n`);
console.log(`build_page: wrote ${join(out, 'index.html')}`);
