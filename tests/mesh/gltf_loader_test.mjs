// Loads a report's GLBs with three.js's GLTFLoader (the loader of model-viewer and most web viewers), in Node, and
// checks what a viewer shows: the spacecraft's z up (glTF +Y), the same extents as the PLY of the same surface in
// the spacecraft's axes, blended materials where the file asks for them, the axes, and the per-vertex data.
// Usage: node gltf_loader_test.mjs TOOLS_JS_DIR REPORT_DIR MIN_TIMEMAP_VERTICES
// Prints one line per check that failed and a summary; exits 1 when any failed.
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [toolsDir, reportDir, minTimemapArg] = process.argv.slice(2);
const minTimemapVertices = Number(minTimemapArg);
const mod = (p) => import(pathToFileURL(path.join(toolsDir, 'node_modules', p)).href);
const THREE = await mod('three/build/three.module.js');
const { GLTFLoader } = await mod('three/examples/jsm/loaders/GLTFLoader.js');

let failures = 0, checks = 0;
function check(ok, what) {
  checks += 1;
  if (!ok) failures += 1, console.log('FAIL ' + what);
}

function parse(bytes) {
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  return new Promise((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
}

// The glTF JSON chunk, to compare what three.js made of it with what the file says.
function glbJson(bytes) {
  const len = bytes.readUInt32LE(12);
  return JSON.parse(bytes.subarray(20, 20 + len).toString('utf8'));
}

// x, y, z bounds of a binary little-endian PLY (cmgatlas's writer: float x y z among the vertex properties).
function plyBounds(file) {
  const bytes = fs.readFileSync(file);
  const end = bytes.indexOf('end_header\n') + 'end_header\n'.length;
  const header = bytes.subarray(0, end).toString('latin1').split('\n');
  const sizes = { uchar: 1, char: 1, short: 2, ushort: 2, int: 4, uint: 4, float: 4, double: 8 };
  let count = 0, inVertex = false, stride = 0;
  const offsets = {};
  for (const line of header) {
    const w = line.split(' ');
    if (w[0] === 'element') inVertex = w[1] === 'vertex', count = inVertex ? Number(w[2]) : count;
    if (w[0] === 'property' && inVertex) offsets[w[2]] = stride, stride += sizes[w[1]];
  }
  // The first vertex's colour, sRGB as PLY readers take it.
  const rgb = ['red', 'green', 'blue'].map((c) => bytes.readUInt8(end + offsets[c]) / 255);
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < count; ++i)
    ['x', 'y', 'z'].forEach((c, k) => {
      const v = bytes.readFloatLE(end + i * stride + offsets[c]);
      lo[k] = Math.min(lo[k], v), hi[k] = Math.max(hi[k], v);
    });
  return { lo, hi, rgb };
}

const srgbToLinear = (v) => (v <= 0.04045 ? v / 12.92 : Math.pow((v + 0.055) / 1.055, 2.4));

const near = (a, b, scale) => Math.abs(a - b) <= 1e-5 * scale;

async function checkGlb(name, bytes, ply) {
  const json = glbJson(bytes);
  const gltf = await parse(bytes);
  const box = new THREE.Box3();
  const lines = [], meshes = [];
  gltf.scene.updateMatrixWorld(true);
  gltf.scene.traverse((o) => {
    if (o.isMesh) meshes.push(o), box.expandByObject(o);
    else if (o.isLine) lines.push(o);
  });
  check(meshes.length > 0, `${name}: no meshes`);
  check(json.asset.extras && /\+Y = spacecraft \+z/.test(json.asset.extras.cmgatlas_axes),
        `${name}: asset.extras.cmgatlas_axes does not state the mapping`);
  if (ply) {
    // glTF (X, Y, Z) = spacecraft (x, z, -y): the loader's box against the PLY's, which keeps the spacecraft's axes.
    const b = plyBounds(ply);
    const s = Math.max(...b.hi.map(Math.abs), ...b.lo.map(Math.abs));
    const want = { lo: [b.lo[0], b.lo[2], -b.hi[1]], hi: [b.hi[0], b.hi[2], -b.lo[1]] };
    ['x', 'y', 'z'].forEach((c, k) => {
      check(near(box.min[c], want.lo[k], s) && near(box.max[c], want.hi[k], s),
            `${name}: three.js ${c} range [${box.min[c]}, ${box.max[c]}], expected [${want.lo[k]}, ${want.hi[k]}]`);
    });
    // glTF's COLOR_0 is linear: the first vertex's colour is the PLY's sRGB colour decoded.
    const col = meshes[0].geometry.attributes.color;
    const got = [col.getX(0), col.getY(0), col.getZ(0)];
    check(got.every((g, k) => Math.abs(g - srgbToLinear(b.rgb[k])) < 2e-3),
          `${name}: first vertex colour ${got} in the GLB, not the PLY's sRGB ${b.rgb} made linear`);
  }
  // The axes: three lines, the spacecraft's z (blue) along +Y, past every mesh.
  check(lines.length === 3, `${name}: ${lines.length} axis lines, expected 3`);
  const blue = lines.find((l) => l.material.color.b > 0.5 && l.material.color.r < 0.5 && l.material.color.g < 0.5);
  if (blue) {
    const lb = new THREE.Box3().setFromObject(blue);
    check(lb.max.y > box.max.y && Math.abs(lb.max.x) < 0.2 * lb.max.y,
          `${name}: the blue (z) axis does not run along +Y past the meshes`);
  } else {
    check(false, `${name}: no blue axis line`);
  }
  // Materials: translucent (transparent, opacity < 1) exactly where the file says BLEND; vertex colours on.
  for (const m of meshes) {
    const gm = json.materials.find((x) => x.name === m.material.name);
    check(gm !== undefined, `${name}: material ${m.material.name} not in the file`);
    if (!gm) continue;
    const blend = gm.alphaMode === 'BLEND';
    check(m.material.transparent === blend && (m.material.opacity < 1) === blend,
          `${name}/${m.name}: transparent ${m.material.transparent}, opacity ${m.material.opacity}, file ${gm.alphaMode}`);
    check(m.material.vertexColors === true, `${name}/${m.name}: vertex colours off`);
  }
  return { meshes, json };
}

async function main() {
  const meshDir = path.join(reportDir, 'meshes');
  const glbs = fs.readdirSync(meshDir).filter((f) => f.endsWith('.glb')).sort();
  check(glbs.length >= 3, `only ${glbs.length} GLBs in ${meshDir}`);
  let translucent = 0, timemaps = 0;
  for (const f of glbs) {
    const ply = path.join(meshDir, f.replace(/\.glb$/, '.ply'));
    const { meshes } = await checkGlb(f, fs.readFileSync(path.join(meshDir, f)), fs.existsSync(ply) ? ply : null);
    translucent += meshes.filter((m) => m.material.transparent).length;
    if (f.startsWith('envelope')) {
      // Table 1: 4hw along z, 2hw along x and y; on glTF Y in a viewer.
      const b = new THREE.Box3();
      meshes.forEach((m) => b.expandByObject(m));
      const size = b.getSize(new THREE.Vector3());
      check(size.y > 1.9 * size.x && size.y > 1.9 * size.z, `${f}: size ${size.x} ${size.y} ${size.z}: z not up`);
    }
    if (f.startsWith('timemap_')) {
      timemaps += 1;
      const g = meshes[0].geometry;
      const n = g.attributes.position.count;
      check(n >= minTimemapVertices, `${f}: ${n} vertices, fewer than ${minTimemapVertices}`);
      for (const a of ['_t_approx_s', f.startsWith('timemap_ratio') ? '_ratio' : '_t_s'])
        check(g.attributes[a] && g.attributes[a].count === n, `${f}: no per-vertex ${a}`);
    }
  }
  check(translucent >= 1, 'no translucent material in any GLB (the singular surfaces have external parts)');
  check(timemaps >= 1, 'no time-map GLB');
  // The interactive views: every GLB inlined in index.html loads, with the mapping and the axes.
  const html = fs.readFileSync(path.join(reportDir, 'index.html'), 'utf8');
  const uris = [...html.matchAll(/data:model\/gltf-binary;base64,([A-Za-z0-9+/=]+)/g)].map((m) => m[1]);
  check(uris.length >= 3, `${uris.length} inlined GLBs in index.html`);
  for (let i = 0; i < uris.length; ++i) {
    const { meshes, json } = await checkGlb(`index.html GLB ${i}`, Buffer.from(uris[i], 'base64'), null);
    if (json.meshes.some((m) => m.name.startsWith('timemap_')))
      check(meshes[0].geometry.attributes.position.count >= minTimemapVertices,
            `index.html GLB ${i}: interactive time map of ${meshes[0].geometry.attributes.position.count} vertices`);
  }
  console.log(`${checks - failures} of ${checks} checks passed, ${glbs.length} GLBs and ${uris.length} inlined`);
  process.exit(failures ? 1 : 0);
}

main().catch((e) => {
  console.log('FAIL ' + (e && e.stack ? e.stack : String(e)));
  process.exit(1);
});
