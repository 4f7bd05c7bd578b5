// Checks .glb files in a real glTF viewer: the Khronos validator, then three.js' GLTFLoader in
// headless Chromium (playwright-core, WebGL on SwiftShader); one PNG screenshot and one pass/fail
// line per file. Driven by tools/view_gltf.sh, which installs the packages this imports.
import { createRequire } from 'node:module';
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';

const [npmDir, outDir, chromiumPath, sizeText, fromText, ...files] = process.argv.slice(2);
const from = fromText.split(',').map(Number);
const require = createRequire(path.join(npmDir, 'package.json'));
const validator = require('gltf-validator');
const { chromium } = require('playwright-core');
const threeDir = path.join(npmDir, 'node_modules', 'three');
const [width, height] = sizeText.split('x').map(Number);

// The page: three.js' own GLTFLoader, nothing changed on the loaded materials. The camera is the
// glb's first camera if it has one, else a perspective camera framing the bounding sphere from
// the direction `from` (default the -z side, a little above: the built-in scenes' cameras look
// along +z; the rooms' inward faces are single-sided, so from outside a viewer sees into them
// through the culled near walls and ceiling).
// The background is magenta, a colour no baked radiosity here has, so holes stand out. After one
// frame the page reports the share of non-background pixels and their mean sRGB colour.
const page = `<!doctype html><html><head><meta charset="utf-8"><link rel="icon" href="data:,"><style>body{margin:0}</style>
<script type="importmap">{"imports":{"three":"/three/build/three.module.js","three/addons/":"/three/examples/jsm/"}}</script>
</head><body><script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
const W = ${width}, H = ${height};
const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
renderer.setSize(W, H);
renderer.setClearColor(0xff00ff, 1);
document.body.appendChild(renderer.domElement);
window.loadModel = (url) => new Promise((resolve, reject) => {
  new GLTFLoader().load(url, (gltf) => {
    const scene = gltf.scene;
    let camera = gltf.cameras.length ? gltf.cameras[0] : null;
    if (camera) {
      camera.aspect = W / H;
      camera.updateProjectionMatrix();
    } else {
      const sphere = new THREE.Box3().setFromObject(scene).getBoundingSphere(new THREE.Sphere());
      const fov = 40;
      const distance = 1.05 * sphere.radius / Math.sin(THREE.MathUtils.degToRad(fov / 2));
      camera = new THREE.PerspectiveCamera(fov, W / H, distance / 100, distance * 3);
      const from = new THREE.Vector3(${from.join(', ')}).normalize().multiplyScalar(distance);
      camera.position.copy(sphere.center).add(from);
      camera.lookAt(sphere.center);
    }
    renderer.render(scene, camera);
    const gl = renderer.getContext();
    const pixels = new Uint8Array(W * H * 4);
    gl.readPixels(0, 0, W, H, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    let covered = 0, white = 0, luma = 0, luma2 = 0;
    const sum = [0, 0, 0];
    for (let i = 0; i < pixels.length; i += 4) {
      if (pixels[i] === 255 && pixels[i + 1] === 0 && pixels[i + 2] === 255) continue;
      ++covered;
      for (let c = 0; c < 3; ++c) sum[c] += pixels[i + c];
      const y = 0.2126 * pixels[i] + 0.7152 * pixels[i + 1] + 0.0722 * pixels[i + 2];
      luma += y;
      luma2 += y * y;
      if (pixels[i] >= 250 && pixels[i + 1] >= 250 && pixels[i + 2] >= 250) ++white;
    }
    const spread = covered ? Math.sqrt(Math.max(0, luma2 / covered - (luma / covered) ** 2)) : 0;
    const m = gltf.scene.getObjectByProperty('isMesh', true)?.material;
    resolve({ covered: covered / (W * H), mean: sum.map((s) => covered ? s / covered : 0), spread,
              white: covered ? white / covered : 0,
              material: m ? { type: m.type, map: !!m.map, mapChannel: m.map?.channel ?? null,
                              mapColorSpace: m.map?.colorSpace ?? null, vertexColors: m.vertexColors } : null,
              camera: gltf.cameras.length ? 'from the glb' : 'framed on the bounding box' });
  }, undefined, (error) => reject(String(error?.message ?? error)));
});
window.pageReady = true;
</script></body></html>`;

const types = { '.js': 'text/javascript', '.glb': 'model/gltf-binary', '.html': 'text/html' };
const server = http.createServer((request, response) => {
  const url = decodeURIComponent(new URL(request.url, 'http://127.0.0.1').pathname);
  let file = null;
  if (url === '/') {
    response.writeHead(200, { 'content-type': 'text/html' });
    response.end(page);
    return;
  }
  if (url.startsWith('/three/')) {
    file = path.join(threeDir, path.normalize(url.slice('/three/'.length)));
    if (!file.startsWith(threeDir + path.sep)) file = null;
  } else if (url.startsWith('/model/')) {
    file = files[Number(url.slice('/model/'.length).split('.')[0])] ?? null;
  }
  if (!file || !fs.existsSync(file)) {
    response.writeHead(404);
    response.end();
    return;
  }
  response.writeHead(200, { 'content-type': types[path.extname(file)] ?? 'application/octet-stream' });
  fs.createReadStream(file).pipe(response);
});
await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
const origin = `http://127.0.0.1:${server.address().port}`;

const browser = await chromium.launch({
  executablePath: chromiumPath,
  // WebGL without a GPU: ANGLE on SwiftShader, which Chromium gates behind the "unsafe" flag.
  args: ['--use-angle=swiftshader', '--use-gl=angle', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
});
let failures = 0;
try {
  const context = await browser.newContext({ viewport: { width, height } });
  const tab = await context.newPage();
  const consoleErrors = [];
  tab.on('console', (message) => { if (message.type() === 'error') consoleErrors.push(message.text()); });
  tab.on('pageerror', (error) => consoleErrors.push(String(error)));
  for (const [index, file] of files.entries()) {
    const problems = [];
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
      uri: path.basename(file),
      externalResourceFunction: (uri) => Promise.resolve(new Uint8Array(fs.readFileSync(path.resolve(path.dirname(file), decodeURIComponent(uri))))),
    }).catch((error) => ({ error: String(error) }));
    if (report.error) {
      problems.push(`validator: ${report.error}`);
    } else {
      const { numErrors, numWarnings } = report.issues;
      if (numErrors || numWarnings) problems.push(`validator: ${numErrors} errors, ${numWarnings} warnings`);
      for (const m of report.issues.messages.filter((m) => m.severity <= 1)) console.log(`  ${m.code} ${m.pointer ?? ''}: ${m.message}`);
    }
    consoleErrors.length = 0;
    await tab.goto(`${origin}/`);
    await tab.waitForFunction(() => window.pageReady === true);
    // <stem>.png; files with the same stem in different folders get -2, -3, ... appended.
    const stem = path.basename(file, path.extname(file));
    const taken = files.slice(0, index).filter((f) => path.basename(f, path.extname(f)) === stem).length;
    const shot = path.join(outDir, stem + (taken ? `-${taken + 1}` : '') + '.png');
    let result = null;
    try {
      result = await tab.evaluate((url) => window.loadModel(url), `/model/${index}.glb`);
      await tab.screenshot({ path: shot });
    } catch (error) {
      problems.push(`three.js: ${String(error.message ?? error).split('\n')[0]}`);
    }
    for (const e of consoleErrors) problems.push(`console: ${e}`);
    if (result) {
      // Nothing drawn, or drawn black (the failure of a lightmap the viewer cannot sample).
      if (result.covered < 0.01) problems.push(`only ${(100 * result.covered).toFixed(2)} % of the frame drawn`);
      else if (Math.max(...result.mean) < 8) problems.push('the model renders black');
      // One flat colour: neither the texture nor vertex colours reached the screen.
      else if (result.spread < 1) problems.push('the model renders in one flat colour');
    }
    const detail = result
      ? `${(100 * result.covered).toFixed(1)} % of the frame drawn, mean sRGB ${result.mean.map((c) => c.toFixed(0)).join(' ')}, ` +
        `luminance spread ${result.spread.toFixed(1)}, ${(100 * result.white).toFixed(1)} % of it white, ` +
        `${result.material?.type}${result.material?.map ? ` with a map on uv${result.material.mapChannel} (${result.material.mapColorSpace})` : ''}` +
        `${result.material?.vertexColors ? ' with vertex colours' : ''}, camera ${result.camera}`
      : 'not rendered';
    const validity = report.error ? '' : `validator ${report.issues.numErrors} errors ${report.issues.numWarnings} warnings; `;
    if (problems.length) ++failures;
    console.log(`${problems.length ? 'FAIL' : 'PASS'} ${file}: ${validity}${detail}${result ? `; screenshot ${shot}` : ''}` +
                (problems.length ? `\n  ${problems.join('\n  ')}` : ''));
  }
} finally {
  await browser.close();
  server.close();
}
process.exit(failures ? 1 : 0);
