// ROAM viewer: plays the first animation of a glTF written by the SDK's exporter.
// Bundled into one classic script (dist/viewer.js) because pages are opened from file://,
// where Chromium blocks ES-module imports and fetch() of local files. The data arrives in
// window.ROAM_SCENE (scene.js, written by build_page.mjs) instead of being fetched.
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const CLEAR_COLOR = 0x1d2127;
const CHECK_AFTER_FRAMES = 3; // frames drawn before the pixel check
const MIN_CHARACTER_PIXELS = 0.001; // fraction of the canvas the character must cover

const statusEl = document.getElementById('status');

function setStatus(attrs, text) {
  for (const [k, v] of Object.entries(attrs)) statusEl.dataset[k] = String(v);
  if (text !== undefined) statusEl.textContent = text;
}

function fail(err) {
  const message = err instanceof Error ? err.message : String(err);
  console.error('[roam-viewer]', err);
  if (statusEl.dataset.state !== 'error') setStatus({ state: 'error', error: message }, `Error: ${message}`);
}
window.addEventListener('error', (e) => fail(e.error || e.message));
window.addEventListener('unhandledrejection', (e) => fail(e.reason));

function base64ToArrayBuffer(b64) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return bytes.buffer;
}

// GLTFLoader plugin that decodes base64 data-URI buffers in place. Left to itself the
// loader fetch()es them: that works, but is an asynchronous load, and headless Chromium's
// virtual time could then expire before the page had finished loading.
class DataUriBuffers {
  constructor(parser) { this.parser = parser; this.name = 'roam_data_uri_buffers'; this.decoded = new Map(); }
  loadBufferView(index) {
    const view = this.parser.json.bufferViews[index];
    const uri = this.parser.json.buffers[view.buffer].uri ?? '';
    const m = /^data:[^,]*;base64,/.exec(uri);
    if (!m) return null; // GLB body or a real URL: the loader's own path
    if (!this.decoded.has(view.buffer)) this.decoded.set(view.buffer, base64ToArrayBuffer(uri.slice(m[0].length)));
    const bytes = this.decoded.get(view.buffer), start = view.byteOffset ?? 0;
    if (start + view.byteLength > bytes.byteLength) {
      throw new Error(`bufferView ${index} ends at byte ${start + view.byteLength}, but buffer ${view.buffer} has ${bytes.byteLength}`);
    }
    return Promise.resolve(bytes.slice(start, start + view.byteLength));
  }
}

// Model entries are {type: 'gltf'|'obj', text} or {type: 'glb', base64}.
async function parseModel(model) {
  if (model.type === 'obj') return { scene: new OBJLoader().parse(model.text), animations: [] };
  const data = model.type === 'glb' ? base64ToArrayBuffer(model.base64) : model.text;
  return new GLTFLoader().register((parser) => new DataUriBuffers(parser)).parseAsync(data, '');
}

// Joints: the skin's joint list when there is one; otherwise the exporter's layout applies
// (one rotation channel per joint node), so count the nodes the first animation drives.
function countJoints(json) {
  if (json.skins?.length) return json.skins[0].joints.length;
  const anim = json.animations?.[0];
  return anim ? new Set(anim.channels.map((c) => c.target.node)).size : 0;
}

function frameCamera(camera, controls, box, view) {
  const centre = box.getCenter(new THREE.Vector3());
  // Look from the side of the direction of travel, a little ahead and above,
  // so a walk reads as a walk rather than a figure moving toward the lens.
  const travel = new THREE.Vector3(box.max.x - box.min.x, 0, box.max.z - box.min.z);
  const along = travel.x > travel.z ? new THREE.Vector3(1, 0, 0) : new THREE.Vector3(0, 0, 1);
  const side = new THREE.Vector3(along.z, 0, -along.x);
  // 'front': from the +Z side, where a seat's sitter faces (DESIGN.md §4), a little to the right.
  const dir = view === 'front'
    ? new THREE.Vector3(0.45, 0.5, 1).normalize()
    : side.add(along.multiplyScalar(0.35)).add(new THREE.Vector3(0, 0.45, 0)).normalize();
  const right = new THREE.Vector3().crossVectors(new THREE.Vector3(0, 1, 0), dir).normalize();
  const up = new THREE.Vector3().crossVectors(dir, right);
  // Closest distance along dir at which every corner of the box is inside the frustum
  // (tighter than fitting the bounding sphere, which leaves long paths tiny).
  const tanV = Math.tan(THREE.MathUtils.degToRad(camera.fov / 2));
  const tanH = tanV * camera.aspect;
  let distance = 1;
  for (let i = 0; i < 8; i++) {
    const p = new THREE.Vector3(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y, i & 4 ? box.max.z : box.min.z).sub(centre);
    const depth = p.dot(dir);
    distance = Math.max(distance, depth + Math.abs(p.dot(right)) / tanH, depth + Math.abs(p.dot(up)) / tanV);
  }
  distance *= 1.1;
  camera.position.copy(centre).addScaledVector(dir, distance);
  camera.near = distance / 100;
  camera.far = distance * 100;
  camera.updateProjectionMatrix();
  controls.target.copy(centre);
  controls.update();
}

async function main() {
  const data = window.ROAM_SCENE;
  if (!data) throw new Error('window.ROAM_SCENE is missing (scene.js did not load)');
  if (!data.gltf && !data.glb) throw new Error('ROAM_SCENE has neither gltf nor glb');
  document.title = data.title || 'ROAM viewer';
  document.getElementById('title').textContent = data.title || '';

  const container = document.getElementById('view');
  // preserveDrawingBuffer lets the self-check (and screenshots) read the canvas after drawing.
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.setSize(container.clientWidth, container.clientHeight);
  renderer.setClearColor(CLEAR_COLOR);
  container.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  scene.add(new THREE.HemisphereLight(0xdde6f0, 0x3a3530, 2.0));
  const sun = new THREE.DirectionalLight(0xffffff, 2.0);
  sun.position.set(3, 6, 4);
  scene.add(sun);

  const gltf = await parseModel(data.glb ? { type: 'glb', base64: data.glb } : { type: 'gltf', text: data.gltf });
  const character = gltf.scene;
  scene.add(character);
  const joints = countJoints(gltf.parser.json);

  let seat = null;
  if (data.seat) {
    seat = (await parseModel(data.seat)).scene;
    // Grey and see-through so the character stays visible where it sits on or passes the seat.
    const material = new THREE.MeshStandardMaterial({ color: 0x9a9a9a, transparent: true, opacity: 0.55, depthWrite: false, side: THREE.DoubleSide });
    seat.traverse((o) => { if (o.isMesh) o.material = material; });
    scene.add(seat);
  }

  const clip = gltf.animations[0];
  const mixer = new THREE.AnimationMixer(character);
  // Frames are the keyframes of the longest track; the exporter samples all channels alike.
  const times = clip ? clip.tracks.reduce((a, t) => (t.times.length > a.length ? t.times : a), []) : [];
  const action = clip ? mixer.clipAction(clip).play() : null;
  // Sets the action's time directly: mixer.setTime() would wrap the last keyframe
  // (t == duration) back to frame 0 under the default LoopRepeat.
  const poseAt = (t) => { if (action) { action.time = t; mixer.update(0); } };

  // Bounds of the whole path: pose the character at every frame and grow one box.
  const bounds = new THREE.Box3();
  for (const t of times.length ? times : [0]) {
    poseAt(t);
    bounds.union(new THREE.Box3().setFromObject(character));
  }
  if (seat) bounds.union(new THREE.Box3().setFromObject(seat));
  if (bounds.isEmpty()) throw new Error('the glTF has no visible geometry');
  bounds.expandByPoint(new THREE.Vector3(bounds.min.x, 0, bounds.min.z)); // keep the floor in view
  poseAt(0);

  // Ground grid at y = 0 with 1 m cells, snapped to whole metres around the path.
  const size = 2 * Math.ceil(Math.max(bounds.max.x - bounds.min.x, bounds.max.z - bounds.min.z) / 2 + 2);
  const grid = new THREE.GridHelper(size, size, 0x8a929c, 0x464c55);
  grid.position.set(Math.round((bounds.min.x + bounds.max.x) / 2), 0, Math.round((bounds.min.z + bounds.max.z) / 2));
  scene.add(grid);

  const camera = new THREE.PerspectiveCamera(40, container.clientWidth / container.clientHeight, 0.01, 1000);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = true;
  frameCamera(camera, controls, bounds, data.view);

  // Playback UI: play/pause and a slider over the keyframes.
  const playBtn = document.getElementById('play');
  const slider = document.getElementById('frame');
  const label = document.getElementById('frame-label');
  const n = times.length;
  slider.max = String(Math.max(n - 1, 0));
  slider.disabled = playBtn.disabled = n === 0;
  let playing = n > 1;
  const frameAt = (t) => { let i = 0; while (i + 1 < n && times[i + 1] <= t + 1e-6) i++; return i; };
  const showFrame = (i) => {
    slider.value = String(i);
    label.textContent = n ? `frame ${i + 1} / ${n}  t = ${(times[i] ?? 0).toFixed(3)} s` : 'no animation';
  };
  const setPlaying = (p) => { playing = p && n > 1; playBtn.textContent = playing ? 'Pause' : 'Play'; };
  playBtn.addEventListener('click', () => setPlaying(!playing));
  slider.addEventListener('input', () => { setPlaying(false); poseAt(times[+slider.value]); showFrame(+slider.value); });
  window.addEventListener('keydown', (e) => { if (e.code === 'Space' && e.target === document.body) { e.preventDefault(); setPlaying(!playing); } });
  setPlaying(playing);
  showFrame(0);
  // index.html#frame=N opens paused on frame N (stills for reports: docs/animation.md).
  const still = /(?:^#|&)frame=(\d+)/.exec(window.location.hash);
  if (still && n > 0) {
    const i = Math.min(+still[1], n - 1);
    setPlaying(false);
    poseAt(times[i]);
    showFrame(i);
  }

  window.addEventListener('resize', () => {
    camera.aspect = container.clientWidth / container.clientHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(container.clientWidth, container.clientHeight);
  });

  // Handles for the browser console and for tests that drive the page.
  window.roamViewer = { scene, camera, controls, character, action, times, poseAt, setPlaying };

  // Self-check for tests: draw a few frames, then read the canvas back. Done here rather
  // than in the animation loop so the status is final as soon as the page has loaded.
  for (let i = 0; i < CHECK_AFTER_FRAMES; i++) renderer.render(scene, camera);
  const visible = characterVisible(renderer, scene, camera, [grid, seat]);
  setStatus({ state: 'loaded', frames: n, joints, nonblank: visible.ok, pixels: visible.pixels, seat: !!seat },
    `${joints} joints, ${n} frames${seat ? ', seat' : ''}`);

  const clock = new THREE.Clock();
  renderer.setAnimationLoop(() => {
    const dt = clock.getDelta();
    if (playing) {
      mixer.update(dt);
      showFrame(frameAt(action.time));
    }
    controls.update();
    renderer.render(scene, camera);
  });
}

// Renders once with only the character and counts pixels that differ from the clear colour,
// so a page where the grid draws but the character does not still reports blank.
function characterVisible(renderer, scene, camera, hide) {
  const gl = renderer.getContext();
  const { x: w, y: h } = renderer.getDrawingBufferSize(new THREE.Vector2());
  const hidden = hide.filter((o) => o && o.visible);
  hidden.forEach((o) => (o.visible = false));
  renderer.clear();
  const clear = new Uint8Array(4);
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, clear);
  renderer.render(scene, camera);
  const px = new Uint8Array(w * h * 4);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
  hidden.forEach((o) => (o.visible = true));
  renderer.render(scene, camera);
  let pixels = 0;
  for (let i = 0; i < px.length; i += 4) {
    const d = Math.abs(px[i] - clear[0]) + Math.abs(px[i + 1] - clear[1]) + Math.abs(px[i + 2] - clear[2]);
    if (d > 24) pixels++;
  }
  return { ok: pixels >= MIN_CHARACTER_PIXELS * w * h, pixels };
}

setStatus({ state: 'loading' }, 'loading…');
main().catch(fail);
