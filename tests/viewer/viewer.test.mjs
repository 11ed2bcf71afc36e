// The viewer in a real browser: headless Chromium (SwiftShader WebGL) opens /viewer on a
// running graspd, gives it the token it asks for, runs a search and checks the grasp
// list, the picture, selection, the numbers, the download link, a search without
// grasps, a third-party GLB, an object from a camera (seen and inferred surface told
// apart), a shared link (the URL holds the view), and that the page
// logged no error. Run by run.sh, which
// starts the service and sets GRASPD_URL, GRASPD_TOKEN, VIEWER_LOGS (and VIEWER_DOC_PNG).
//
// Last line: "N passed, N failed"; exit code 1 on any failure.
import puppeteer from 'puppeteer-core';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { contractGlb } from './glb.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const base = process.env.GRASPD_URL;
const token = process.env.GRASPD_TOKEN || '';
const logs = process.env.VIEWER_LOGS || path.join(here, '../../target/test-logs');
const docPng = process.env.VIEWER_DOC_PNG || '';
const chromium = process.env.CHROMIUM || '/usr/bin/chromium';
const BOX_GLB = path.join(here, '../fixtures/models/gltf_box/Box.glb');
const MILK_PCD = path.join(here, '../fixtures/clouds/milk.pcd');

// The request the page builds from its defaults plus these choices.
const REQUEST = { object: 'builtin:mug', hand: { gripper: 'builtin:robotiq-2f-85' }, search: { candidates: 2000, seed: 7 } };

let passed = 0, failed = 0;
function check(name, ok, detail = '') {
  if (ok) { passed++; console.log(`ok    ${name}`); } else { failed++; console.log(`FAIL  ${name}`); if (detail) console.log(`      ${String(detail).slice(0, 600)}`); }
  return ok;
}
function finish(code) {
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(code ?? (failed ? 1 : 0));
}
const deadline = setTimeout(() => { check('the suite finishes within 150 s', false); finish(1); }, 150_000);

async function direct(body, accept = 'application/json') {
  const resp = await fetch(`${base}/v1/search`, {
    method: 'POST',
    headers: { 'content-type': 'application/json', accept, authorization: `Bearer ${token}` },
    body: JSON.stringify(body),
  });
  return resp;
}

// Runs in the page: the canvas's pixels; the share of non-background pixels in its
// middle quarter; the shares of red and of green ones; and, against the previous
// call's picture, how many pixels changed.
function readCanvas() {
  return new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => {
    const c = document.getElementById('canvas'), w = c.width, h = c.height;
    const t = document.createElement('canvas'); t.width = w; t.height = h;
    const ctx = t.getContext('2d'); ctx.drawImage(c, 0, 0);
    const d = ctx.getImageData(0, 0, w, h).data;
    const bg = [d[0], d[1], d[2]]; // a corner is background
    let fg = 0, middle = 0, red = 0, changed = 0, redAll = 0, greenAll = 0, amberAll = 0, greyAll = 0;
    const prev = window.__viewerTestPrev;
    for (let y = 0; y < h; y++) {
      for (let x = 0; x < w; x++) {
        const i = (y * w + x) * 4;
        if (d[i] > d[i + 1] + 60 && d[i] > d[i + 2] + 60) redAll++;
        if (d[i + 1] > d[i] + 60 && d[i + 1] > d[i + 2] + 60) greenAll++;
        // colours::INFERRED under any light, in sRGB: green 0.8-0.9 of red, blue 0.5-0.72.
        if (d[i] > 60 && d[i + 1] > 0.8 * d[i] && d[i + 1] < 0.9 * d[i] && d[i + 2] > 0.5 * d[i] && d[i + 2] < 0.72 * d[i]) amberAll++;
        if (Math.abs(d[i] - d[i + 2]) < 24 && Math.abs(d[i] - d[i + 1]) < 16 && Math.max(Math.abs(d[i] - bg[0]), Math.abs(d[i + 1] - bg[1]), Math.abs(d[i + 2] - bg[2])) > 16) greyAll++;
        if (prev && prev.length === d.length && Math.max(Math.abs(d[i] - prev[i]), Math.abs(d[i + 1] - prev[i + 1]), Math.abs(d[i + 2] - prev[i + 2])) > 24) changed++;
        if (x < w / 4 || x >= 3 * w / 4 || y < h / 4 || y >= 3 * h / 4) continue;
        middle++;
        if (Math.max(Math.abs(d[i] - bg[0]), Math.abs(d[i + 1] - bg[1]), Math.abs(d[i + 2] - bg[2])) > 16) fg++;
        if (d[i] > d[i + 1] + 60 && d[i] > d[i + 2] + 60) red++;
      }
    }
    window.__viewerTestPrev = d;
    resolve({ w, h, bg, share: fg / middle, redShare: red / middle, red: redAll / (w * h), green: greenAll / (w * h), amber: amberAll / (w * h), grey: greyAll / (w * h), changed: prev ? changed : null });
  })));
}

const state = (page) => page.$eval('body', (b) => b.dataset.state);
async function waitState(page, states, timeout = 60_000) {
  await page.waitForFunction((s) => s.includes(document.body.dataset.state), { timeout }, states);
  return state(page);
}
const text = (page, sel) => page.$eval(sel, (e) => e.textContent);
const visible = (page, sel) => page.$eval(sel, (e) => !e.hidden && e.getClientRects().length > 0);

async function main() {
  fs.mkdirSync(logs, { recursive: true });
  const expected = await (await direct(REQUEST)).json();
  check('a direct POST /v1/search of the request answers grasps', Array.isArray(expected.grasps) && expected.grasps.length >= 2,
    JSON.stringify(expected).slice(0, 300));
  const glbType = (await direct(REQUEST, 'model/gltf-binary')).headers.get('content-type') || '';
  const serverGlb = glbType.startsWith('model/gltf-binary');
  console.log(`      the service answers ${glbType} to Accept: model/gltf-binary: the page draws ${serverGlb ? "the service's GLB" : 'its own GLB from the JSON answer'}`);

  const browser = await puppeteer.launch({
    executablePath: chromium,
    headless: true,
    args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--window-size=1280,900'],
  });
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1280, height: 900 });
    const errors = [], foreign = [];
    let phase = 'token';
    page.on('console', (m) => { if (m.type() === 'error') errors.push({ phase, text: m.text() }); });
    page.on('pageerror', (e) => errors.push({ phase, text: `page error: ${e.message}` }));
    page.on('requestfailed', (r) => errors.push({ phase, text: `request failed: ${r.url()} ${r.failure()?.errorText}` }));
    page.on('request', (r) => { const u = r.url(); if (!u.startsWith(base) && !u.startsWith('blob:') && !u.startsWith('data:')) foreign.push(u); });

    // The page is public; its API calls need the token, which it asks for.
    const resp = await page.goto(`${base}/viewer`, { waitUntil: 'load' });
    check('GET /viewer answers the page without a token', resp.status() === 200 && resp.headers()['content-type'].startsWith('text/html'), `${resp.status()} ${resp.headers()['content-type']}`);
    check('the lists answer 401 and the page asks for the token', (await waitState(page, ['token', 'ready', 'error'])) === 'token' && await visible(page, '#token-box'));
    await page.type('#token', token);
    await page.click('#token-form button[type=submit]');
    check('with the token the objects and hands are listed', (await waitState(page, ['ready', 'error', 'token'])) === 'ready', await text(page, '#status'));
    check('the 401s were the only console errors before the token', errors.every((e) => /401/.test(e.text)), JSON.stringify(errors));
    phase = 'search';
    const objects = await page.$$eval('#object option', (os) => os.map((o) => o.value));
    const hands = await page.$$eval('#hand option', (os) => os.map((o) => o.value));
    check('the object select lists builtin:mug and builtin:box', objects.includes('builtin:mug') && objects.includes('builtin:box'), objects.join(' '));
    check('the hand select lists the built-in hands', ['builtin:robotiq-2f-85', 'builtin:franka-hand', 'builtin:allegro'].every((h) => hands.includes(h)), hands.join(' '));

    // The search.
    await page.select('#object', REQUEST.object);
    await page.select('#hand', REQUEST.hand.gripper);
    await page.$eval('#candidates', (e, v) => { e.value = v; }, String(REQUEST.search.candidates));
    await page.$eval('#seed', (e, v) => { e.value = v; }, String(REQUEST.search.seed));
    const t0 = Date.now();
    await page.click('#run');
    const done = await waitState(page, ['done', 'error']);
    console.log(`      search and scene in ${Date.now() - t0} ms`);
    check('the search runs to the end', done === 'done', await text(page, '#status'));
    const sent = JSON.parse(await text(page, '#request'));
    check('the page sent the request the test expects', JSON.stringify(sent) === JSON.stringify(REQUEST), JSON.stringify(sent));
    const items = await page.$$eval('#grasps li', (ls) => ls.map((l) => l.textContent));
    check(`the grasp list has the ${expected.grasps.length} grasps of a direct search`, items.length === expected.grasps.length, `${items.length} listed`);
    check('the first grasp is selected, with its rank and score', items[0]?.startsWith('#1 ') && items[0].includes(String(Number(expected.grasps[0].score.toPrecision(4)))), items[0]);
    const sceneErr = await visible(page, '#scene-error');
    if (serverGlb) check("the service's GLB is drawn without an error line", !sceneErr, await text(page, '#scene-error'));
    else check('without a GLB from the service the page says so and draws from the JSON', sceneErr && /bounding box/.test(await text(page, '#scene-error')), await text(page, '#scene-error'));

    const first = await page.evaluate(readCanvas);
    check(`the canvas shows the object (${(first.share * 100).toFixed(1)}% of its middle is not background)`, first.share > 0.08, JSON.stringify(first));

    // Another grasp: another picture, its numbers beside it.
    await page.click('#grasps li:nth-child(2)');
    const second = await page.evaluate(readCanvas);
    check(`selecting grasp 2 changes the picture (${second.changed} pixels)`, second.changed > 100, JSON.stringify(second));
    check('grasp 2 is marked selected', await page.$eval('#grasps li:nth-child(2)', (l) => l.getAttribute('aria-selected') === 'true'));
    // The camera: a left drag orbits, the wheel zooms, "reset view" comes back.
    const canvas = await page.$('#canvas'), boxc = await canvas.boundingBox();
    const cx = boxc.x + boxc.width / 2, cy = boxc.y + boxc.height / 2;
    await page.mouse.move(cx, cy); await page.mouse.down(); await page.mouse.move(cx + 80, cy + 30, { steps: 4 }); await page.mouse.up();
    check('a left drag orbits the camera', (await page.evaluate(readCanvas)).changed > 1000);
    await page.mouse.wheel({ deltaY: -400 });
    check('the wheel zooms', (await page.evaluate(readCanvas)).changed > 1000);
    await page.click('#reframe');
    await page.evaluate(() => { window.__viewerTestPrev = null; });
    const again = await page.evaluate(readCanvas);
    check('"reset view" frames the scene as before', Math.abs(again.share - second.share) < 0.01, `${again.share} vs ${second.share}`);

    const g2 = expected.grasps[1];
    const detail = await text(page, '#detail');
    check('the detail shows grasp 2 with every score', detail.includes('Grasp #2') && Object.keys(g2.scores).every((k) => detail.includes(k)), detail.slice(0, 400));
    const fingerRows = await page.$$eval('#detail table', (ts) => ts.find((t) => t.textContent.includes('friction use'))?.rows.length - 1);
    check("the detail has one row per finger with force, friction use and margin", fingerRows === g2.contacts.length, `${fingerRows} rows`);
    check('the detail shows the pose', /Pose \(.+\)position\[.+\]quaternion xyzw\[/.test(detail), detail.slice(0, 400));
    const moveit = await page.$eval('#moveit', (t) => t.value).catch(() => '');
    let parsed = null; try { parsed = JSON.parse(moveit); } catch { /* checked below */ }
    check('the moveit block is there as JSON, equal to the answer\'s', parsed && JSON.stringify(parsed) === JSON.stringify(g2.moveit), moveit.slice(0, 200));
    check('the moveit block has a copy button', await page.$$eval('#detail button', (bs) => bs.some((b) => b.textContent === 'copy')));

    const shot = path.join(logs, 'viewer.png');
    await page.screenshot({ path: shot });
    console.log(`      screenshot: ${shot}`);
    if (docPng) { fs.copyFileSync(shot, docPng); console.log(`      copied to ${docPng}`); }

    // The download link holds the GLB it shows.
    const dl = await page.$eval('#download', async (a) => {
      const buf = new Uint8Array(await (await fetch(a.href)).arrayBuffer());
      return { hidden: a.hidden, href: a.href, name: a.download, magic: String.fromCharCode(...buf.slice(0, 4)), length: buf.length };
    });
    check('the "download .glb" link is a blob of a GLB', !dl.hidden && dl.href.startsWith('blob:') && dl.magic === 'glTF' && dl.name.endsWith('.glb'), JSON.stringify(dl));

    // A search nothing survives: the hint and the rejection counts.
    await page.$eval('#mass', (e) => { e.value = '1000'; });
    await page.click('#run');
    check('a search for a 1000 kg mug runs to the end', (await waitState(page, ['done', 'error'])) === 'done', await text(page, '#status'));
    const none = await page.$$eval('#grasps li', (ls) => ls.length);
    const hint = await visible(page, '#hint') ? await text(page, '#hint') : '';
    const rejected = await page.$$eval('#rejected tr', (rs) => rs.map((r) => r.textContent));
    check('it lists no grasp and shows the hint', none === 0 && hint.length > 10, `${none} grasps, hint ${hint}`);
    check('the rejection counts are shown', rejected.length >= 2 && rejected.some((r) => /\d/.test(r)) && await visible(page, '#rejected'), rejected.join(' | '));
    await page.screenshot({ path: path.join(logs, 'viewer-no-grasp.png') });

    // A search in a scene: the poses each obstacle refused.
    await page.$eval('#mass', (e) => { e.value = ''; });
    await page.$eval('#scene-ref', (e) => { e.value = '{"obstacles": [{"name": "wall", "box": {"size": [0.02, 0.3, 0.3]}, "pose": {"position": [0.15, 0, 0]}}]}'; });
    await page.click('#run');
    check('a search in a scene runs to the end', (await waitState(page, ['done', 'error'])) === 'done', await text(page, '#status'));
    const sentScene = JSON.parse(await text(page, '#request')).scene;
    check('the page sent the scene', sentScene?.obstacles?.[0]?.name === 'wall', JSON.stringify(sentScene));
    const refusedBy = await page.$$eval('#obstacles tr', (rs) => rs.map((r) => r.textContent));
    check('the poses each obstacle refused are shown', await visible(page, '#obstacles') && refusedBy.some((r) => /^wall\d+$/.test(r)), refusedBy.join(' | '));
    await page.screenshot({ path: path.join(logs, 'viewer-scene.png') });
    await page.$eval('#scene-ref', (e) => { e.value = ''; });

    // A GLB from elsewhere (a matrix node, u16 indices, a red material) draws too.
    const box = fs.readFileSync(BOX_GLB).toString('base64');
    const shown = await page.evaluate((b64) => {
      const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      return window.graspdViewer.showGlb(bytes.buffer, 'Box.glb');
    }, box);
    const boxPixels = await page.evaluate(readCanvas);
    check(`Box.glb (glTF sample) draws its red box (${(boxPixels.redShare * 100).toFixed(1)}% red)`, shown.items === 1 && boxPixels.redShare > 0.08, JSON.stringify({ shown, boxPixels }));

    // A GLB shaped like the service's: selecting a grasp shows its subtree, hides the other's.
    const info = await page.evaluate((b64) => {
      const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      const shown = window.graspdViewer.showGlb(bytes.buffer, 'contract.glb');
      window.graspdViewer.select(1);
      return shown;
    }, contractGlb().toString('base64'));
    const one = await page.evaluate(readCanvas);
    await page.evaluate(() => window.graspdViewer.select(2));
    const two = await page.evaluate(readCanvas);
    check('in a GLB of two grasps, selecting grasp_1 shows its (red) marker only', info.grasps === 2 && one.red > 0.002 && one.green === 0, JSON.stringify({ info, one }));
    check('selecting grasp_2 shows its (green) marker only', two.green > 0.002 && two.red === 0, JSON.stringify(two));

    // An object from a camera (PCL's milk.pcd, one Kinect view): the seen surface and
    // the inferred one drawn apart, the key with the seen share, and each finger's "seen".
    phase = 'cloud';
    const milk = await (await fetch(`${base}/v1/objects?format=pcd&name=milk`, {
      method: 'POST', headers: { 'content-type': 'application/octet-stream', authorization: `Bearer ${token}` }, body: fs.readFileSync(MILK_PCD),
    })).json();
    check('milk.pcd uploads as an object from a cloud', typeof milk.report?.cloud?.observed_fraction === 'number', JSON.stringify(milk).slice(0, 300));
    const CLOUD = { object: milk.id, hand: 'builtin:barrett-bh8', candidates: '2000', seed: '1', mass: '0.3', contacts_on: 'any' };
    await page.goto(`${base}/viewer?${new URLSearchParams(CLOUD)}`, { waitUntil: 'load' });
    check('a search on the cloud object runs to the end', (await waitState(page, ['done', 'error', 'token'])) === 'done', await text(page, '#status'));
    check('the page sent contacts_on from the link', JSON.parse(await text(page, '#request')).search?.contacts_on === 'any', await text(page, '#request'));
    const cloudScene = await page.evaluate(() => window.graspdViewer.page.sceneInfo);
    check("the service's scene has the cloud's inferred surface and its seen share",
      cloudScene?.inferred === true && Math.abs(cloudScene.observed - milk.report.cloud.observed_fraction) < 1e-9, JSON.stringify(cloudScene));
    const key = await visible(page, '#surface-key') ? await text(page, '#surface-key') : '';
    const share = `${Math.round(milk.report.cloud.observed_fraction * 100)}% of the surface`;
    check('the key tells seen from inferred, with the seen share', key.includes(share) && /inferred/.test(key), key);
    const cloudPixels = await page.evaluate(readCanvas);
    check(`the picture shows both the seen (grey, ${(cloudPixels.grey * 100).toFixed(1)}%) and the inferred (amber, ${(cloudPixels.amber * 100).toFixed(1)}%) surface`,
      cloudPixels.grey > 0.01 && cloudPixels.amber > 0.01, JSON.stringify(cloudPixels));
    const seenColumn = await page.$$eval('#detail table', (ts) => { const t = ts.find((x) => x.textContent.includes('friction use')); return t ? [...t.rows].map((r) => r.cells[r.cells.length - 1].textContent) : []; });
    check('the finger table says of each contact whether it was seen', seenColumn[0] === 'seen' && seenColumn.slice(1).length > 0 && seenColumn.slice(1).every((c) => c === 'yes' || c === 'no, inferred'), seenColumn.join(' | '));
    const cloudShot = path.join(logs, 'viewer-cloud.png');
    await page.screenshot({ path: cloudShot });
    console.log(`      screenshot: ${cloudShot}`);
    if (docPng) { const to = path.join(path.dirname(docPng), 'viewer-cloud.png'); fs.copyFileSync(cloudShot, to); console.log(`      copied to ${to}`); }

    // A shared link: the URL names the object, hand, load, search and grasp; opening it
    // shows that view and runs that search; changes go back into the URL.
    phase = 'link';
    const LINK = { object: 'builtin:box', hand: 'builtin:franka-hand', candidates: '600', seed: '4', mass: '0.3', grasp: '2' };
    const LINKED = { object: 'builtin:box', load: { mass: 0.3 }, hand: { gripper: 'builtin:franka-hand' }, search: { candidates: 600, seed: 4 } };
    const linked = await (await direct(LINKED)).json();
    check('a direct search of the link\'s request answers at least 2 grasps', linked.grasps?.length >= 2, JSON.stringify(linked).slice(0, 300));
    await page.goto(`${base}/viewer?${new URLSearchParams(LINK)}`, { waitUntil: 'load' });
    check('opening a link runs its search to the end', (await waitState(page, ['done', 'error', 'token'])) === 'done', await text(page, '#status'));
    const form = await page.evaluate(() => Object.fromEntries(['object', 'hand', 'candidates', 'seed', 'mass'].map((k) => [k, document.getElementById(k).value])));
    check('the link sets the object, hand, load and search', ['object', 'hand', 'candidates', 'seed', 'mass'].every((k) => form[k] === LINK[k]), JSON.stringify(form));
    const sentLink = JSON.parse(await text(page, '#request'));
    check("the page sends the link's request", JSON.stringify(sentLink) === JSON.stringify(LINKED), JSON.stringify(sentLink));
    const rankOf = () => page.$eval('#grasps li[aria-selected=true]', (l) => l.dataset.rank).catch(() => null);
    check("the link's grasp is selected", (await rankOf()) === '2' && (await text(page, '#detail')).includes('Grasp #2'), await rankOf());
    // Another seed, run, another grasp: the URL follows.
    await page.$eval('#seed', (e) => { e.value = '5'; e.dispatchEvent(new Event('input', { bubbles: true })); });
    await page.click('#run');
    check('the search with seed 5 runs', (await waitState(page, ['done', 'error'])) === 'done', await text(page, '#status'));
    await page.click('#grasps li:nth-child(2)');
    const url = new URL(page.url());
    check('the URL follows the form and the selection', url.searchParams.get('seed') === '5' && url.searchParams.get('grasp') === '2' && url.searchParams.get('object') === 'builtin:box', page.url());
    await page.click('#copy-link');
    const copied = await page.$eval('#copy-link', (b) => b.dataset.copied);
    check('"copy link" copies the page\'s URL', copied === page.url(), `${copied} vs ${page.url()}`);
    const seen = await text(page, '#detail');
    await page.goto(copied, { waitUntil: 'load' });
    check('the copied link runs its search', (await waitState(page, ['done', 'error', 'token'])) === 'done', await text(page, '#status'));
    const reopened = await page.evaluate(() => ({ object: document.getElementById('object').value, hand: document.getElementById('hand').value }));
    check('the copied link shows the same object, hand and grasp, with the same numbers',
      reopened.object === 'builtin:box' && reopened.hand === 'builtin:franka-hand' && (await rankOf()) === '2' && (await text(page, '#detail')) === seen,
      JSON.stringify(reopened));

    check('the page asked nothing of any other origin', foreign.length === 0, foreign.join(' '));
    const after = errors.filter((e) => e.phase !== 'token');
    check('no console error and no page error', after.length === 0, JSON.stringify(after));
  } finally {
    await browser.close();
  }
}

main().then(() => { clearTimeout(deadline); finish(); }, (e) => { check('the suite runs without an exception', false, e.stack || e); finish(1); });
