// graspd viewer. Runs POST /v1/search, lists the ranked grasps with their numbers, and
// draws the search's glTF scene (the same request with Accept: model/gltf-binary) with
// a small WebGL renderer of its own: GLB parsing, the node tree and its transforms,
// TRIANGLES / LINES / POINTS in their materials' colours, an orbit camera.
// No third-party code; no network but this service.
// One file on purpose: it is the page's one script, served as one route of the
// contract (`/viewer/viewer.js`), with no bundler and no module loader. Its sections
// (4x4 maths, GLB parsing, the WebGL renderer, the fallback scene, the page) are in
// the order each uses the one before; splitting them would add routes and requests
// for the page without separating anything a reader needs apart.
'use strict';
(() => {
  const $ = (id) => document.getElementById(id);
  const TOKEN_KEY = 'graspd.token';
  const GLB_TYPE = 'model/gltf-binary';

  // ---------------------------------------------------------------- 4x4 maths
  // Column-major, as glTF and WebGL store them.
  const M4 = {
    identity: () => new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]),
    mul(a, b) {
      const o = new Float32Array(16);
      for (let c = 0; c < 4; c++) {
        for (let r = 0; r < 4; r++) {
          let s = 0;
          for (let k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
          o[c * 4 + r] = s;
        }
      }
      return o;
    },
    // translation * rotation (quaternion x y z w) * scale
    fromTRS(t = [0, 0, 0], q = [0, 0, 0, 1], s = [1, 1, 1]) {
      const [x, y, z, w] = q;
      const o = new Float32Array([
        (1 - 2 * (y * y + z * z)) * s[0], 2 * (x * y + z * w) * s[0], 2 * (x * z - y * w) * s[0], 0,
        2 * (x * y - z * w) * s[1], (1 - 2 * (x * x + z * z)) * s[1], 2 * (y * z + x * w) * s[1], 0,
        2 * (x * z + y * w) * s[2], 2 * (y * z - x * w) * s[2], (1 - 2 * (x * x + y * y)) * s[2], 0,
        t[0], t[1], t[2], 1]);
      return o;
    },
    // A row-major 4x4 (graspd's `pose.matrix`) as column-major.
    fromRows(rows) {
      const o = new Float32Array(16);
      for (let r = 0; r < 4; r++) for (let c = 0; c < 4; c++) o[c * 4 + r] = rows[r][c];
      return o;
    },
    perspective(fovy, aspect, near, far) {
      const f = 1 / Math.tan(fovy / 2), nf = 1 / (near - far);
      return new Float32Array([f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1,
        0, 0, 2 * far * near * nf, 0]);
    },
    lookAt(eye, target, up) {
      const z = V3.norm(V3.sub(eye, target)), x = V3.norm(V3.cross(up, z)), y = V3.cross(z, x);
      return new Float32Array([x[0], y[0], z[0], 0, x[1], y[1], z[1], 0, x[2], y[2], z[2], 0,
        -V3.dot(x, eye), -V3.dot(y, eye), -V3.dot(z, eye), 1]);
    },
    point(m, p) {
      return [m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12],
        m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
        m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]];
    },
    // The inverse transpose of the upper 3x3 (normals under non-uniform scale).
    normalMatrix(m) {
      const a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9], i = m[10];
      const A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
      const det = a * A + b * B + c * C || 1;
      return new Float32Array([A / det, B / det, C / det,
        -(b * i - c * h) / det, (a * i - c * g) / det, -(a * h - b * g) / det,
        (b * f - c * e) / det, -(a * f - c * d) / det, (a * e - b * d) / det]);
    },
  };
  const V3 = {
    sub: (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]],
    add: (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]],
    scale: (a, s) => [a[0] * s, a[1] * s, a[2] * s],
    dot: (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2],
    cross: (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]],
    len: (a) => Math.hypot(a[0], a[1], a[2]),
    norm(a) { const l = V3.len(a) || 1; return [a[0] / l, a[1] / l, a[2] / l]; },
  };

  // ---------------------------------------------------------------- GLB parsing
  const COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
  // componentType: [bytes, DataView getter, max of a normalized integer]
  const COMPONENT_TYPES = {
    5120: [1, 'getInt8', 127], 5121: [1, 'getUint8', 255], 5122: [2, 'getInt16', 32767],
    5123: [2, 'getUint16', 65535], 5125: [4, 'getUint32', 0], 5126: [4, 'getFloat32', 0],
  };

  // The JSON chunk and the BIN chunk of a glTF 2.0 binary file.
  function parseGlb(buffer) {
    const dv = new DataView(buffer);
    if (buffer.byteLength < 20 || dv.getUint32(0, true) !== 0x46546c67) throw new Error('not a GLB file (no glTF magic)');
    if (dv.getUint32(4, true) !== 2) throw new Error(`GLB version ${dv.getUint32(4, true)}, not 2`);
    const length = Math.min(dv.getUint32(8, true), buffer.byteLength);
    let json = null, bin = null;
    for (let off = 12; off + 8 <= length;) {
      const len = dv.getUint32(off, true), type = dv.getUint32(off + 4, true), start = off + 8;
      if (start + len > length) throw new Error('truncated GLB chunk');
      if (type === 0x4e4f534a && !json) json = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, start, len)));
      else if (type === 0x004e4942 && !bin) bin = new DataView(buffer, start, len);
      off = start + ((len + 3) & ~3);
    }
    if (!json) throw new Error('GLB without a JSON chunk');
    if (json.extensionsRequired?.length) throw new Error(`the GLB needs ${json.extensionsRequired.join(', ')}`);
    return { json, bin };
  }

  // An accessor's elements, flat (count * components), as `Out` (Float32Array by default).
  function readAccessor(doc, index, Out = Float32Array) {
    const acc = doc.json.accessors?.[index];
    if (!acc) throw new Error(`no accessor ${index}`);
    const size = COMPONENTS[acc.type], ct = COMPONENT_TYPES[acc.componentType];
    if (!size || !ct) throw new Error(`accessor ${index}: unsupported ${acc.type} / ${acc.componentType}`);
    const out = new Out(acc.count * size);
    if (acc.bufferView === undefined) return out; // all zeros (sparse accessors are not read)
    const view = doc.json.bufferViews[acc.bufferView];
    if (!doc.bin || (view.buffer ?? 0) !== 0) throw new Error(`accessor ${index} is not in the GLB's BIN chunk`);
    const [bytes, getter, max] = ct;
    const stride = view.byteStride || bytes * size;
    const base = (view.byteOffset || 0) + (acc.byteOffset || 0);
    if (acc.count > 0 && base + stride * (acc.count - 1) + bytes * size > Math.min(doc.bin.byteLength, (view.byteOffset || 0) + view.byteLength)) {
      throw new Error(`accessor ${index} overruns its buffer view`);
    }
    const norm = acc.normalized && max ? max : 0;
    for (let i = 0; i < acc.count; i++) {
      for (let k = 0; k < size; k++) {
        const v = doc.bin[getter](base + i * stride + k * bytes, true);
        out[i * size + k] = norm ? Math.max(v / norm, -1) : v;
      }
    }
    return out;
  }

  // Vertex data per index (the renderer draws unindexed, so WebGL 1 needs no extension).
  function gather(data, size, indices) {
    const out = new Float32Array(indices.length * size), n = data.length / size;
    for (let i = 0; i < indices.length; i++) {
      const j = indices[i];
      if (j >= n) throw new Error(`index ${j} past ${n} vertices`);
      for (let k = 0; k < size; k++) out[i * size + k] = data[j * size + k];
    }
    return out;
  }

  // Per-face normals of unindexed triangles (flat shading when a mesh has no NORMAL).
  function faceNormals(pos) {
    const out = new Float32Array(pos.length);
    for (let t = 0; t + 8 < pos.length; t += 9) {
      const a = [pos[t], pos[t + 1], pos[t + 2]];
      const n = V3.norm(V3.cross(V3.sub([pos[t + 3], pos[t + 4], pos[t + 5]], a), V3.sub([pos[t + 6], pos[t + 7], pos[t + 8]], a)));
      for (let k = 0; k < 9; k++) out[t + k] = n[k % 3];
    }
    return out;
  }

  // The draw list of a parsed GLB: every primitive of the default scene with its world
  // matrix, colour, and the rank of the `grasp_<rank>` node it belongs to (or null).
  function sceneOf(doc) {
    const json = doc.json, nodes = json.nodes || [];
    let roots = json.scenes?.[json.scene ?? 0]?.nodes;
    if (!roots) {
      const children = new Set(nodes.flatMap((n) => n.children || []));
      roots = nodes.map((_, i) => i).filter((i) => !children.has(i));
    }
    const scene = { items: [], grasps: new Map(), min: [Infinity, Infinity, Infinity], max: [-Infinity, -Infinity, -Infinity] };
    const walk = (i, parent, grasp, depth) => {
      const node = nodes[i];
      if (!node || depth > 64) throw new Error(`bad node tree at node ${i}`);
      const local = node.matrix ? Float32Array.from(node.matrix) : M4.fromTRS(node.translation, node.rotation, node.scale);
      const world = M4.mul(parent, local);
      const m = /^grasp_(\d+)$/.exec(node.name || '');
      if (m) { grasp = Number(m[1]); scene.grasps.set(grasp, node.extras ?? null); }
      // An object from a cloud: its seen share, and its inferred surface drawn apart.
      if (node.name === 'object' && typeof node.extras?.observed_fraction === 'number') scene.observed = node.extras.observed_fraction;
      if (node.name === 'object' && Array.isArray(node.extras?.viewpoint)) scene.viewpoint = M4.point(world, node.extras.viewpoint);
      if (node.name === 'object_inferred') scene.inferred = true;
      if (node.mesh !== undefined) {
        for (const prim of json.meshes[node.mesh].primitives) {
          const item = primitive(doc, prim, world, grasp, node.name || `node ${i}`);
          if (item) {
            scene.items.push(item);
            for (let v = 0; v < item.pos.length; v += 3) {
              const p = M4.point(world, [item.pos[v], item.pos[v + 1], item.pos[v + 2]]);
              for (let k = 0; k < 3; k++) { scene.min[k] = Math.min(scene.min[k], p[k]); scene.max[k] = Math.max(scene.max[k], p[k]); }
            }
          }
        }
      }
      for (const c of node.children || []) walk(c, world, grasp, depth + 1);
    };
    for (const r of roots) walk(r, M4.identity(), null, 0);
    return scene;
  }

  function primitive(doc, prim, world, grasp, name) {
    const a = prim.attributes || {};
    if (a.POSITION === undefined) return null;
    const mode = prim.mode ?? 4;
    let pos = readAccessor(doc, a.POSITION);
    let nrm = a.NORMAL !== undefined ? readAccessor(doc, a.NORMAL) : null;
    let col = a.COLOR_0 !== undefined ? readAccessor(doc, a.COLOR_0) : null;
    const colSize = col ? COMPONENTS[doc.json.accessors[a.COLOR_0].type] : 4;
    if (prim.indices !== undefined) {
      const idx = readAccessor(doc, prim.indices, Uint32Array);
      pos = gather(pos, 3, idx);
      if (nrm) nrm = gather(nrm, 3, idx);
      if (col) col = gather(col, colSize, idx);
    }
    if (!nrm && mode === 4) nrm = faceNormals(pos);
    const mat = doc.json.materials?.[prim.material] || {};
    const color = mat.pbrMetallicRoughness?.baseColorFactor || [1, 1, 1, 1];
    return { name, mode, pos, nrm, col, colSize, color, blend: mat.alphaMode === 'BLEND', world, normalMat: M4.normalMatrix(world), grasp, count: pos.length / 3 };
  }

  // ---------------------------------------------------------------- WebGL renderer
  const VERTEX = `
    attribute vec3 aPos; attribute vec3 aNormal; attribute vec4 aColor;
    uniform mat4 uModel, uViewProj; uniform mat3 uNormalMat;
    varying vec3 vNormal; varying vec4 vColor;
    void main() {
      gl_Position = uViewProj * uModel * vec4(aPos, 1.0);
      vNormal = uNormalMat * aNormal; vColor = aColor; gl_PointSize = 6.0;
    }`;
  const FRAGMENT = `
    precision mediump float;
    uniform vec4 uColor; uniform float uLit, uDim; uniform vec3 uLight, uBg;
    varying vec3 vNormal; varying vec4 vColor;
    void main() {
      vec4 c = uColor * vColor;
      if (uLit > 0.5) c.rgb *= 0.35 + 0.65 * abs(dot(normalize(vNormal), uLight)); // two-sided Lambert, headlight
      c.rgb = mix(c.rgb, uBg, uDim);                       // a dimmed grasp fades into the background
      gl_FragColor = vec4(pow(c.rgb, vec3(1.0 / 2.2)), c.a); // glTF colours are linear
    }`;
  const BG = [0.13, 0.15, 0.18]; // sRGB clear colour
  const BG_LINEAR = BG.map((c) => c ** 2.2);
  const FOV = 0.6; // vertical field of view, rad

  class Renderer {
    constructor(canvas) {
      this.canvas = canvas;
      // preserveDrawingBuffer: the picture stays readable (screenshots, toDataURL).
      const gl = canvas.getContext('webgl', { antialias: true, preserveDrawingBuffer: true });
      if (!gl) throw new Error('this browser has no WebGL');
      this.gl = gl;
      this.program = program(gl, VERTEX, FRAGMENT);
      this.loc = {};
      for (const n of ['aPos', 'aNormal', 'aColor']) this.loc[n] = gl.getAttribLocation(this.program, n);
      for (const n of ['uModel', 'uViewProj', 'uNormalMat', 'uColor', 'uLit', 'uDim', 'uLight', 'uBg']) this.loc[n] = gl.getUniformLocation(this.program, n);
      this.scene = null;
      this.selected = null;
      this.dimOthers = false;
      this.cam = { target: [0, 0, 0], yaw: 0.7, pitch: 0.5, dist: 1, radius: 1 };
      this.pending = false;
      this.controls();
    }

    setScene(scene) {
      const gl = this.gl;
      for (const it of this.scene?.items || []) for (const b of it.buffers) gl.deleteBuffer(b);
      for (const it of scene.items) {
        const buf = (data) => { const b = gl.createBuffer(); gl.bindBuffer(gl.ARRAY_BUFFER, b); gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW); return b; };
        it.posBuf = buf(it.pos);
        it.nrmBuf = it.nrm ? buf(it.nrm) : null;
        it.colBuf = it.col ? buf(it.col) : null;
        it.buffers = [it.posBuf, it.nrmBuf, it.colBuf].filter(Boolean);
      }
      this.scene = scene;
      this.frame();
    }

    // Looks at the scene's bounds from the default direction; at an object from one camera,
    // from beside that camera, so that the seen surface faces the viewer with the
    // inferred one at its edge.
    frame() {
      const s = this.scene;
      if (!s || !isFinite(s.min[0])) return this.draw();
      this.cam.target = V3.scale(V3.add(s.min, s.max), 0.5);
      this.cam.radius = Math.max(V3.len(V3.sub(s.max, s.min)) / 2, 1e-6);
      this.cam.dist = this.cam.radius / Math.sin(FOV / 2) * 1.05;
      this.cam.yaw = 0.7; this.cam.pitch = 0.5;
      const d = s.viewpoint && V3.sub(s.viewpoint, this.cam.target), len = d && V3.len(d);
      if (len > 0) {
        this.cam.yaw = Math.atan2(d[0], d[2]) + 0.6;
        this.cam.pitch = Math.max(-1.2, Math.min(1.2, Math.asin(d[1] / len) + 0.3));
      }
      this.draw();
    }

    select(rank) { this.selected = rank; this.draw(); }

    eye() {
      const { target, yaw, pitch, dist } = this.cam;
      return V3.add(target, V3.scale([Math.cos(pitch) * Math.sin(yaw), Math.sin(pitch), Math.cos(pitch) * Math.cos(yaw)], dist));
    }

    // Draws on the next animation frame (once, however many changes came first).
    draw() {
      if (this.pending) return;
      this.pending = true;
      requestAnimationFrame(() => { this.pending = false; this.render(); });
    }

    render() {
      const gl = this.gl, c = this.canvas, dpr = window.devicePixelRatio || 1;
      const w = Math.max(1, Math.round(c.clientWidth * dpr)), h = Math.max(1, Math.round(c.clientHeight * dpr));
      if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
      gl.viewport(0, 0, w, h);
      gl.clearColor(BG[0], BG[1], BG[2], 1);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      if (!this.scene) return;
      const { dist, radius, target } = this.cam, eye = this.eye();
      const near = Math.max(dist - 4 * radius, dist / 1000), far = dist + 4 * radius;
      const viewProj = M4.mul(M4.perspective(FOV, w / h, near, far), M4.lookAt(eye, target, [0, 1, 0]));
      gl.useProgram(this.program);
      gl.enable(gl.DEPTH_TEST);
      gl.uniformMatrix4fv(this.loc.uViewProj, false, viewProj);
      // The light comes from over the viewer's left shoulder, so faces differ in shade.
      const back = V3.norm(V3.sub(eye, target)), right = V3.norm(V3.cross([0, 1, 0], back)), up = V3.cross(back, right);
      gl.uniform3fv(this.loc.uLight, V3.norm(V3.add(back, V3.add(V3.scale(up, 0.6), V3.scale(right, -0.4)))));
      gl.uniform3fv(this.loc.uBg, BG_LINEAR);
      const shown = this.scene.items.map((it) => [it, this.dimOf(it)]).filter(([, dim]) => dim !== null);
      // Opaque first, then the translucent (friction cones) without writing depth.
      for (const blend of [false, true]) {
        if (blend) { gl.enable(gl.BLEND); gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA); gl.depthMask(false); }
        for (const [it, dim] of shown) if (it.blend === blend) this.drawItem(it, dim);
      }
      gl.disable(gl.BLEND); gl.depthMask(true);
    }

    // null: hidden; otherwise how far the item fades into the background.
    dimOf(it) {
      if (it.grasp === null || this.selected === null || it.grasp === this.selected) return 0;
      return this.dimOthers ? 0.8 : null;
    }

    drawItem(it, dim) {
      const gl = this.gl, loc = this.loc;
      gl.uniformMatrix4fv(loc.uModel, false, it.world);
      gl.uniformMatrix3fv(loc.uNormalMat, false, it.normalMat);
      gl.uniform4fv(loc.uColor, it.color);
      gl.uniform1f(loc.uLit, it.nrm ? 1 : 0);
      gl.uniform1f(loc.uDim, dim);
      const attrib = (l, b, size, constant) => {
        if (l < 0) return;
        if (b) { gl.bindBuffer(gl.ARRAY_BUFFER, b); gl.enableVertexAttribArray(l); gl.vertexAttribPointer(l, size, gl.FLOAT, false, 0, 0); }
        else { gl.disableVertexAttribArray(l); gl.vertexAttrib4fv(l, constant); }
      };
      attrib(loc.aPos, it.posBuf, 3, [0, 0, 0, 1]);
      attrib(loc.aNormal, it.nrmBuf, 3, [0, 0, 1, 0]);
      attrib(loc.aColor, it.colBuf, it.colSize, [1, 1, 1, 1]);
      gl.drawArrays(it.mode, 0, it.count);
    }

    // Left drag orbits, right or shift drag pans, the wheel zooms.
    controls() {
      const c = this.canvas;
      let drag = null;
      c.addEventListener('contextmenu', (e) => e.preventDefault());
      c.addEventListener('pointerdown', (e) => {
        drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey };
        c.setPointerCapture(e.pointerId);
      });
      c.addEventListener('pointermove', (e) => {
        if (!drag) return;
        const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
        drag.x = e.clientX; drag.y = e.clientY;
        const cam = this.cam;
        if (drag.pan) {
          const fwd = V3.norm(V3.sub(cam.target, this.eye())), right = V3.norm(V3.cross(fwd, [0, 1, 0])), up = V3.cross(right, fwd);
          const perPixel = 2 * cam.dist * Math.tan(FOV / 2) / Math.max(c.clientHeight, 1);
          cam.target = V3.add(cam.target, V3.add(V3.scale(right, -dx * perPixel), V3.scale(up, dy * perPixel)));
        } else {
          cam.yaw -= dx * 0.01;
          cam.pitch = Math.max(-1.55, Math.min(1.55, cam.pitch + dy * 0.01));
        }
        this.draw();
      });
      const end = () => { drag = null; };
      c.addEventListener('pointerup', end);
      c.addEventListener('pointercancel', end);
      c.addEventListener('wheel', (e) => {
        e.preventDefault();
        this.cam.dist *= Math.exp(Math.max(-1, Math.min(1, e.deltaY * 0.001)));
        this.draw();
      }, { passive: false });
      window.addEventListener('resize', () => this.draw());
    }
  }

  function program(gl, vs, fs) {
    const shader = (type, src) => {
      const s = gl.createShader(type);
      gl.shaderSource(s, src); gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(`shader: ${gl.getShaderInfoLog(s)}`);
      return s;
    };
    const p = gl.createProgram();
    gl.attachShader(p, shader(gl.VERTEX_SHADER, vs));
    gl.attachShader(p, shader(gl.FRAGMENT_SHADER, fs));
    gl.linkProgram(p);
    if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(`program: ${gl.getProgramInfoLog(p)}`);
    return p;
  }

  // ---------------------------------------------------------------- fallback scene
  // While the service answers no GLB, the page writes one from the JSON answer, in the
  // same shape as the service's (a Z-up root node, `object`, `centre_of_mass`,
  // `wrench_axis`, `grasp_<rank>`), with the object's bounding box standing in for its mesh.
  class GlbWriter {
    constructor(generator) {
      this.json = { asset: { version: '2.0', generator }, scene: 0, scenes: [{ nodes: [] }], nodes: [], meshes: [], materials: [], accessors: [], bufferViews: [], buffers: [{ byteLength: 0 }] };
      this.parts = []; this.length = 0;
    }
    accessor(floats, type) {
      const data = Float32Array.from(floats), size = COMPONENTS[type];
      this.json.bufferViews.push({ buffer: 0, byteOffset: this.length, byteLength: data.byteLength });
      const acc = { bufferView: this.json.bufferViews.length - 1, componentType: 5126, count: data.length / size, type };
      if (type === 'VEC3') {
        acc.min = [0, 1, 2].map((k) => Math.min(...data.filter((_, i) => i % 3 === k)));
        acc.max = [0, 1, 2].map((k) => Math.max(...data.filter((_, i) => i % 3 === k)));
      }
      this.parts.push(data); this.length += data.byteLength;
      this.json.accessors.push(acc);
      return this.json.accessors.length - 1;
    }
    // A mesh of one primitive: mode 4 TRIANGLES (with normals) or 1 LINES (with colours).
    mesh({ mode, pos, nrm, colors, color, blend }) {
      const attributes = { POSITION: this.accessor(pos, 'VEC3') };
      if (nrm) attributes.NORMAL = this.accessor(nrm, 'VEC3');
      if (colors) attributes.COLOR_0 = this.accessor(colors, 'VEC4');
      const material = { pbrMetallicRoughness: { baseColorFactor: color, metallicFactor: 0, roughnessFactor: 1 } };
      if (blend) { material.alphaMode = 'BLEND'; material.doubleSided = true; }
      this.json.materials.push(material);
      this.json.meshes.push({ primitives: [{ attributes, mode, material: this.json.materials.length - 1 }] });
      return this.json.meshes.length - 1;
    }
    node(props, parent = null) {
      this.json.nodes.push(props);
      const i = this.json.nodes.length - 1;
      if (parent === null) this.json.scenes[0].nodes.push(i);
      else (this.json.nodes[parent].children ||= []).push(i);
      return i;
    }
    toArrayBuffer() {
      this.json.buffers[0].byteLength = this.length;
      let text = new TextEncoder().encode(JSON.stringify(this.json));
      const jsonLen = (text.length + 3) & ~3, binLen = (this.length + 3) & ~3;
      const out = new Uint8Array(12 + 8 + jsonLen + 8 + binLen), dv = new DataView(out.buffer);
      dv.setUint32(0, 0x46546c67, true); dv.setUint32(4, 2, true); dv.setUint32(8, out.length, true);
      dv.setUint32(12, jsonLen, true); dv.setUint32(16, 0x4e4f534a, true);
      out.fill(0x20, 20, 20 + jsonLen); out.set(text, 20);
      let off = 20 + jsonLen;
      dv.setUint32(off, binLen, true); dv.setUint32(off + 4, 0x004e4942, true); off += 8;
      for (const p of this.parts) { out.set(new Uint8Array(p.buffer), off); off += p.byteLength; }
      return out.buffer;
    }
  }

  // Unindexed triangles with face normals of an axis-aligned box.
  function boxTriangles(min, max) {
    const c = (i) => [i & 1 ? max[0] : min[0], i & 2 ? max[1] : min[1], i & 4 ? max[2] : min[2]];
    const faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    const pos = [];
    for (const [a, b, d, e] of faces) for (const i of [a, b, d, a, d, e]) pos.push(...c(i));
    return { pos, nrm: Array.from(faceNormals(Float32Array.from(pos))) };
  }

  // The 12 edges of an axis-aligned box, as LINES.
  function boxEdges(min, max) {
    const c = (i) => [i & 1 ? max[0] : min[0], i & 2 ? max[1] : min[1], i & 4 ? max[2] : min[2]];
    const pos = [];
    for (let i = 0; i < 8; i++) for (const bit of [1, 2, 4]) if (!(i & bit)) pos.push(...c(i), ...c(i | bit));
    return pos;
  }

  // An octahedron of radius r at p (a contact marker).
  function octahedron(p, r) {
    const v = [[r, 0, 0], [-r, 0, 0], [0, r, 0], [0, -r, 0], [0, 0, r], [0, 0, -r]].map((d) => V3.add(p, d));
    const pos = [];
    for (const x of [0, 1]) for (const y of [2, 3]) for (const z of [4, 5]) {
      const tri = (x + y + z) % 2 ? [x, z, y] : [x, y, z];
      for (const i of tri) pos.push(...v[i]);
    }
    return { pos, nrm: Array.from(faceNormals(Float32Array.from(pos))) };
  }

  function glbFromAnswer(answer) {
    const w = new GlbWriter('graspd viewer (from the JSON answer)');
    const frame = answer.pose_frame?.frame_id || answer.frame || 'object';
    const root = w.node({ name: frame, rotation: [-Math.SQRT1_2, 0, 0, Math.SQRT1_2] }); // Z-up to glTF's Y-up
    const bb = answer.object?.bounding_box || [[-0.05, -0.05, -0.05], [0.05, 0.05, 0.05]];
    const radius = Math.max(V3.len(V3.sub(bb[1], bb[0])) / 2, 1e-6);
    const objMatrix = answer.pose_frame?.object_pose?.matrix;
    const place = objMatrix ? { matrix: Array.from(M4.fromRows(objMatrix)) } : {};
    // The box is translucent, with its edges drawn, so the contacts inside it show.
    const object = w.node({ name: 'object', mesh: w.mesh({ mode: 4, ...boxTriangles(bb[0], bb[1]), color: [0.55, 0.57, 0.6, 0.35], blend: true }), ...place }, root);
    w.node({ name: 'object_edges', mesh: w.mesh({ mode: 1, pos: boxEdges(bb[0], bb[1]), color: [0.55, 0.57, 0.6, 1] }) }, object);
    const com = answer.object?.com || V3.scale(V3.add(bb[0], bb[1]), 0.5), s = radius * 0.08;
    const cross = [-s, 0, 0, s, 0, 0, 0, -s, 0, 0, s, 0, 0, 0, -s, 0, 0, s].map((d, i) => d + com[i % 3]);
    w.node({ name: 'centre_of_mass', mesh: w.mesh({ mode: 1, pos: cross, color: [1, 0.8, 0, 1] }), ...place }, root);
    const axis = answer.wrench?.axis;
    if (axis) {
      const a = V3.add(axis.point, V3.scale(axis.direction, -radius)), b = V3.add(axis.point, V3.scale(axis.direction, radius));
      w.node({ name: 'wrench_axis', mesh: w.mesh({ mode: 1, pos: [...a, ...b], color: [0.9, 0.3, 0.9, 1] }), ...place }, root);
    }
    const grasps = answer.grasps || [];
    const maxForce = Math.max(1e-9, ...grasps.flatMap((g) => g.contacts.map((c) => V3.len(c.force))));
    for (const g of grasps) {
      const node = w.node({ name: `grasp_${g.rank}`, extras: { rank: g.rank, score: g.score, status: g.status } }, root);
      const contacts = w.node({ name: `grasp_${g.rank}_contacts`, ...place }, node); // contacts are in the object frame
      g.contacts.forEach((c, i) => {
        w.node({ name: `contact_${i}`, mesh: w.mesh({ mode: 4, ...octahedron(c.position, radius * 0.06), color: [0.1, 0.75, 1, 1] }) }, contacts);
        // The force the finger applies, pointing into the object, scaled to the largest.
        const tip = V3.add(c.position, V3.scale(c.force, -0.6 * radius / maxForce));
        w.node({ name: `force_${i}`, mesh: w.mesh({ mode: 1, pos: [...tip, ...c.position], color: [1, 0.25, 0.1, 1] }) }, contacts);
      });
      if (g.pose?.matrix) { // the TCP triad: X red, Y green, Z (approach) blue
        const l = radius * 0.5;
        const pos = [0, 0, 0, l, 0, 0, 0, 0, 0, 0, l, 0, 0, 0, 0, 0, 0, l];
        const colors = [1, 0, 0, 1, 1, 0, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 1];
        w.node({ name: 'tcp', matrix: Array.from(M4.fromRows(g.pose.matrix)), mesh: w.mesh({ mode: 1, pos, colors, color: [1, 1, 1, 1] }) }, node);
      }
    }
    return w.toArrayBuffer();
  }

  // ---------------------------------------------------------------- the page
  const page = { renderer: null, answer: null, selected: null, glbUrl: null, busy: false, urlApplied: false, wantGrasp: null };

  class ApiError extends Error {
    constructor(message, status) { super(message); this.status = status; }
  }

  // fetch with the token; a problem answer becomes an ApiError naming its title, detail and pointer.
  async function api(path, { method = 'GET', body, accept = 'application/json' } = {}) {
    const headers = { accept };
    if (body !== undefined) headers['content-type'] = 'application/json';
    const token = sessionStorage.getItem(TOKEN_KEY);
    if (token) headers.authorization = `Bearer ${token}`;
    let resp;
    try {
      resp = await fetch(path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
    } catch (e) {
      throw new ApiError(`${method} /${path}: no answer (${e.message})`, 0);
    }
    if (resp.status === 401) {
      askForToken(token ? 'The service refused this token.' : 'This service needs a token.');
      throw new ApiError(`${method} /${path}: 401, a token is needed`, 401);
    }
    if (!resp.ok) {
      const p = await resp.json().catch(() => null);
      const where = p?.pointer ? ` (at ${p.pointer})` : '';
      throw new ApiError(`${method} /${path}: ${resp.status} ${p?.title ?? resp.statusText}${p?.detail ? `: ${p.detail}` : ''}${where}`, resp.status);
    }
    return resp;
  }

  function setState(s) { document.body.dataset.state = s; }
  function status(text, isError = false) { const n = $('status'); n.textContent = text; n.classList.toggle('error', isError); }
  function sceneError(text) { const n = $('scene-error'); n.textContent = text || ''; n.hidden = !text; }

  function askForToken(why) {
    $('token-why').textContent = why;
    $('token-box').hidden = false;
    $('token').focus();
  }

  function el(tag, props = {}, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(props)) if (k in e) e[k] = v; else e.setAttribute(k, v);
    e.append(...children);
    return e;
  }

  // Numbers as a person reads them: 4 significant digits, exponents only when tiny or huge.
  function fmt(x) {
    if (x === null || x === undefined) return '—';
    if (typeof x === 'boolean') return x ? 'yes' : 'no';
    if (typeof x !== 'number') return typeof x === 'object' ? JSON.stringify(x) : String(x);
    if (Number.isInteger(x)) return String(x);
    const a = Math.abs(x);
    return a !== 0 && (a < 1e-3 || a >= 1e5) ? x.toExponential(3) : String(Number(x.toPrecision(4)));
  }
  const vec = (v) => (Array.isArray(v) ? `[${v.map(fmt).join(', ')}]` : fmt(v));

  function table(rows, head) {
    const t = el('table');
    if (head) t.append(el('tr', {}, ...head.map((h) => el('th', {}, h))));
    const numeric = (c) => /^[-+\d.[\]e, ]+$/.test(c);
    for (const r of rows) t.append(el('tr', {}, ...r.map((c, i) => el(i ? 'td' : 'th', i && numeric(c) ? { className: 'num' } : {}, c))));
    return t;
  }

  // The page's state lives in its URL, so a link shows what its sender saw. The names are
  // a contract: object, hand (empty: no hand model), candidates, seed, grasp (the selected
  // rank), mass, gravity (off), force and couple (x,y,z), scene (a stored scene's id or a
  // scene as JSON), contacts_on (observed or any, for an object from a camera).
  function urlOfState() {
    const p = new URLSearchParams();
    p.set('object', $('object').value);
    p.set('hand', $('hand').value);
    for (const k of ['candidates', 'seed', 'mass']) { const v = $(k).value.trim(); if (v !== '') p.set(k, v); }
    if (!$('gravity').checked) p.set('gravity', 'off');
    for (const name of ['force', 'couple']) {
      const v = vector(name);
      if (v.some((x) => x !== 0)) p.set(name, v.join(','));
    }
    const scene = $('scene-ref').value.trim();
    if (scene) p.set('scene', scene);
    if ($('contacts-on').value) p.set('contacts_on', $('contacts-on').value);
    if (page.selected !== null && page.selected !== undefined) p.set('grasp', String(page.selected));
    return `${location.pathname}?${p}`;
  }

  function updateUrl() {
    if (page.urlApplied) history.replaceState(null, '', urlOfState());
  }

  // Sets the form from the URL; true when it names an object (then the search runs).
  function applyUrl() {
    const p = new URLSearchParams(location.search);
    const choose = (select, id) => {
      if (![...select.options].some((o) => o.value === id)) select.append(el('option', { value: id }, `${id} (not listed)`));
      select.value = id;
    };
    if (p.has('object')) choose($('object'), p.get('object'));
    if (p.has('hand')) choose($('hand'), p.get('hand'));
    for (const k of ['candidates', 'seed', 'mass']) if (p.has(k)) $(k).value = p.get(k);
    if (p.has('gravity')) $('gravity').checked = p.get('gravity') !== 'off';
    for (const name of ['force', 'couple']) {
      if (!p.has(name)) continue;
      const v = p.get(name).split(',').map(Number);
      document.querySelectorAll(`.vec[data-name=${name}] input`).forEach((input, i) => { input.value = String(v[i] || 0); });
    }
    if (p.has('scene')) $('scene-ref').value = p.get('scene');
    if (p.has('contacts_on')) $('contacts-on').value = p.get('contacts_on');
    page.wantGrasp = p.has('grasp') ? Number(p.get('grasp')) : null;
    return p.has('object');
  }

  async function loadLists() {
    setState('loading');
    try {
      const [objects, hands] = await Promise.all([
        api('v1/objects').then((r) => r.json()),
        api('v1/hands').then((r) => r.json()),
      ]);
      // Built-ins by id; stored ones (content ids) by name and the id's start.
      const label = (x) => (x.id.startsWith('builtin:') ? x.id : `${x.name} (${x.id.slice(0, 10)}…)`);
      fillSelect($('object'), objects.objects.map((o) => [o.id, label(o)]), 'builtin:mug');
      fillSelect($('hand'), [['', 'no hand model (3 fingers)'], ...hands.hands.map((h) => [h.id, `${label(h)} · ${h.fingers} fingers`])], 'builtin:robotiq-2f-85');
      status(`${objects.objects.length} objects, ${hands.hands.length} hands`);
      setState('ready');
      if (!page.urlApplied) {
        const run = applyUrl();
        page.urlApplied = true;
        if (run) await runSearch();
        else updateUrl();
      }
    } catch (e) {
      status(e.message, true);
      setState(e.status === 401 ? 'token' : 'error');
    }
  }

  function fillSelect(select, options, preferred) {
    const previous = select.value;
    select.replaceChildren(...options.map(([value, text]) => el('option', { value }, text)));
    const ids = options.map(([v]) => v);
    select.value = ids.includes(previous) && previous ? previous : ids.includes(preferred) ? preferred : ids[0] ?? '';
  }

  // The three numbers of the form's vector field `name` (force, couple), blanks as 0.
  function vector(name) {
    return [...document.querySelectorAll(`.vec[data-name=${name}] input`)].map((i) => Number(i.value) || 0);
  }

  // The search request the form describes; fields left at their defaults are left out.
  function request() {
    const num = (id) => { const v = $(id).value.trim(); return v === '' ? null : Number(v); };
    const load = {};
    if (!$('gravity').checked) load.gravity = [0, 0, 0];
    if (num('mass') !== null) load.mass = num('mass');
    for (const name of ['force', 'couple']) { const v = vector(name); if (v.some((x) => x !== 0)) load[name] = v; }
    const req = { object: $('object').value };
    if (Object.keys(load).length) req.load = load;
    if ($('hand').value) req.hand = { gripper: $('hand').value };
    const search = {};
    if (num('candidates') !== null) search.candidates = Math.round(num('candidates'));
    if (num('seed') !== null) search.seed = Math.round(num('seed'));
    if ($('contacts-on').value) search.contacts_on = $('contacts-on').value;
    req.search = search;
    // A scene: inline JSON, or a stored one by id (with or without its "scene:").
    const scene = $('scene-ref').value.trim();
    if (scene.startsWith('{')) {
      try { req.scene = JSON.parse(scene); } catch { req.scene = scene; }
    } else if (scene) {
      req.scene = scene.startsWith('scene:') ? scene : `scene:${scene}`;
    }
    return req;
  }

  async function runSearch(ev) {
    ev?.preventDefault();
    if (page.busy) return;
    page.busy = true; $('run').disabled = true;
    setState('searching');
    const req = request();
    $('request').textContent = JSON.stringify(req, null, 2);
    status(`searching ${req.object}…`);
    sceneError('');
    try {
      const answer = await (await api('v1/search', { method: 'POST', body: req })).json();
      showAnswer(answer);
      status(`${answer.grasps.length} grasps on ${answer.object.id} in ${fmt(answer.stats.elapsed_ms)} ms`);
      await showSceneOf(req, answer);
      setState('done');
    } catch (e) {
      status(e.message, true);
      setState(e.status === 401 ? 'token' : 'error');
    } finally {
      page.busy = false; $('run').disabled = false;
    }
  }

  // The service's GLB of the same request; the page's own from the JSON when there is none.
  async function showSceneOf(req, answer) {
    if (!page.renderer) return; // no WebGL: the error line says so already
    let why;
    try {
      const resp = await api('v1/search', { method: 'POST', body: req, accept: GLB_TYPE });
      const type = (resp.headers.get('content-type') || '').split(';')[0].trim();
      if (type === GLB_TYPE) {
        showGlb(await resp.arrayBuffer(), `${answer.object.id}.glb`);
        return;
      }
      why = `the service answered ${type || 'no content type'}, not a GLB scene`;
    } catch (e) {
      why = `no GLB scene: ${e.message}`;
    }
    sceneError(`${why}; drawing the grasps from the JSON answer on the object's bounding box instead`);
    showGlb(glbFromAnswer(answer), `${answer.object.id}-from-json.glb`);
  }

  // Parses and draws a GLB, and offers it for download. Throws on a malformed file.
  function showGlb(buffer, filename = 'scene.glb') {
    const scene = sceneOf(parseGlb(buffer));
    page.renderer.setScene(scene);
    page.renderer.select(page.selected);
    if (page.glbUrl) URL.revokeObjectURL(page.glbUrl);
    page.glbUrl = URL.createObjectURL(new Blob([buffer], { type: GLB_TYPE }));
    const a = $('download');
    a.href = page.glbUrl; a.download = filename.replace(/[^\w.-]+/g, '_'); a.hidden = false;
    const key = $('surface-key');
    key.hidden = scene.observed === undefined;
    if (!key.hidden) {
      $('seen-share').textContent = `${Math.round(scene.observed * 100)}% of the surface`;
      $('inferred-part').hidden = !scene.inferred;
    }
    page.sceneInfo = { items: scene.items.length, grasps: scene.grasps.size, min: scene.min, max: scene.max, observed: scene.observed, inferred: !!scene.inferred };
    return page.sceneInfo;
  }

  function showAnswer(answer) {
    page.answer = answer;
    const st = answer.stats, list = $('grasps');
    $('summary').textContent = `${answer.grasps.length} grasps · ${st.candidates} candidates, ${st.evaluated} evaluated, ${st.feasible ?? '—'} feasible${st.posed !== undefined ? `, ${st.posed} posed` : ''} · ${fmt(st.elapsed_ms)} ms`;
    const hint = $('hint');
    const none = answer.grasps.length === 0;
    hint.textContent = answer.hint ? `${none ? 'No grasp' : 'Hint'}: ${answer.hint}` : none ? 'No grasp found.' : '';
    hint.hidden = !hint.textContent;
    list.replaceChildren(...answer.grasps.map((g) => {
      const li = el('li', { tabIndex: 0, role: 'option' }, `#${g.rank} · score ${fmt(g.score)} · ${g.status}${g.width !== undefined ? ` · width ${fmt(g.width)} m` : ''}`);
      li.dataset.rank = g.rank;
      li.addEventListener('click', () => select(g.rank));
      li.addEventListener('keydown', (e) => {
        const next = { ArrowDown: li.nextElementSibling, ArrowUp: li.previousElementSibling }[e.key];
        if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); select(g.rank); }
        else if (next) { e.preventDefault(); next.focus(); select(Number(next.dataset.rank)); }
      });
      return li;
    }));
    const rejected = Object.entries(st.rejected || {}).sort((a, b) => b[1] - a[1]);
    const nonzero = rejected.filter(([, n]) => n > 0), zero = rejected.filter(([, n]) => n === 0).map(([k]) => k);
    const rows = nonzero.map(([k, n]) => [k, String(n)]);
    if (zero.length) rows.push(['none', zero.join(', ')]);
    $('rejected').replaceChildren(...table(rows, ['reason', 'candidates']).childNodes);
    $('rejected-box').hidden = false;
    // With a scene: each obstacle and the hand poses it refused.
    const obstacles = st.by_obstacle || [];
    $('obstacles').replaceChildren(...table(obstacles.map((o) => [o.obstacle, String(o.refused)]), ['obstacle', 'poses refused']).childNodes);
    $('obstacles-box').hidden = obstacles.length === 0;
    // A link's grasp when the answer has it, else the best.
    const wanted = answer.grasps.find((g) => g.rank === page.wantGrasp);
    page.wantGrasp = null;
    select(wanted ? wanted.rank : answer.grasps.length ? answer.grasps[0].rank : null);
  }

  function select(rank) {
    page.selected = rank;
    for (const li of $('grasps').children) li.setAttribute('aria-selected', String(Number(li.dataset.rank) === rank));
    page.renderer?.select(rank);
    const g = page.answer?.grasps.find((x) => x.rank === rank);
    $('detail').replaceChildren(...(g ? detail(g) : []));
    updateUrl();
  }

  // Every number of one grasp.
  function detail(g) {
    const out = [el('h3', {}, `Grasp #${g.rank}`)];
    const head = [['score', fmt(g.score)], ['status', g.status]];
    for (const k of ['strategy', 'fingers', 'refined', 'max_finger_force', 'width', 'open_width']) if (g[k] !== undefined) head.push([k, fmt(g[k])]);
    if (g.residual) head.push(['residual force, moment', `${fmt(g.residual.force)}, ${fmt(g.residual.moment)}`]);
    out.push(table(head));
    out.push(el('h3', {}, 'Scores'), table(Object.entries(g.scores).map(([k, v]) => [k, fmt(v)])));
    if (g.quality) {
      out.push(el('h3', {}, 'Quality'), table(Object.entries(g.quality).map(([k, v]) => [k, v && typeof v === 'object' ? JSON.stringify(v) : fmt(v)])));
    }
    // On an object from a cloud every contact says whether the camera saw its surface.
    const seen = g.contacts.some((c) => c.observed !== undefined);
    out.push(el('h3', {}, 'Fingers'), table(g.contacts.map((c, i) => [
      String(i), fmt(V3.len(c.force)), fmt(c.normal_force), fmt(c.friction_use), fmt(c.margin), fmt(c.tan_phi_actual), g.efforts ? fmt(g.efforts[i]) : '—',
      ...(seen ? [c.observed ? 'yes' : 'no, inferred'] : []),
    ]), ['finger', '|force| N', 'normal N', 'friction use', 'margin', 'tan φ', 'effort N', ...(seen ? ['seen'] : [])]));
    out.push(table(g.contacts.map((c, i) => [`${i} at`, vec(c.position)])));
    if (g.pose) {
      const rows = [['position', vec(g.pose.position)], ['quaternion xyzw', vec(g.pose.quaternion)]];
      if (g.approach) rows.push(['approach', vec(g.approach)]);
      if (g.closing) rows.push(['closing', vec(g.closing)]);
      out.push(el('h3', {}, `Pose (${page.answer.pose_frame?.frame_id ?? 'planning frame'})`), table(rows));
    }
    if (g.moveit) {
      const text = el('textarea', { readOnly: true, id: 'moveit', spellcheck: false }, JSON.stringify(g.moveit, null, 2));
      const copy = el('button', { type: 'button' }, 'copy');
      copy.addEventListener('click', () => copyText(text, copy));
      out.push(el('h3', {}, 'moveit_msgs/Grasp ', copy), text);
    } else {
      out.push(el('p', {}, 'No hand model: no pose and no moveit block.'));
    }
    return out;
  }

  async function copyText(textarea, button) {
    const label = button.textContent;
    try {
      await navigator.clipboard.writeText(textarea.value);
    } catch {
      textarea.select();
      document.execCommand('copy'); // older browsers and insecure origins
    }
    button.textContent = 'copied';
    setTimeout(() => { button.textContent = label; }, 1500);
  }

  // The page's URL, absolute, to the clipboard (kept on the button for tests).
  function copyLink() {
    updateUrl();
    const button = $('copy-link');
    button.dataset.copied = location.href;
    const text = el('textarea', { readOnly: true, className: 'offscreen' }, location.href);
    document.body.append(text);
    copyText(text, button).finally(() => text.remove());
  }

  function start() {
    try {
      page.renderer = new Renderer($('canvas'));
      page.renderer.draw();
    } catch (e) {
      sceneError(`cannot draw: ${e.message}`);
    }
    $('search-form').addEventListener('submit', runSearch);
    $('reframe').addEventListener('click', () => page.renderer?.frame());
    $('copy-link').addEventListener('click', copyLink);
    $('search-form').addEventListener('input', updateUrl);
    $('search-form').addEventListener('change', updateUrl);
    $('show-all').addEventListener('change', (e) => { if (page.renderer) { page.renderer.dimOthers = e.target.checked; page.renderer.draw(); } });
    $('token-show').addEventListener('click', () => { $('token-box').hidden = !$('token-box').hidden; });
    $('token').value = sessionStorage.getItem(TOKEN_KEY) || '';
    $('token-form').addEventListener('submit', (e) => {
      e.preventDefault();
      const t = $('token').value.trim();
      if (t) sessionStorage.setItem(TOKEN_KEY, t); else sessionStorage.removeItem(TOKEN_KEY);
      $('token-box').hidden = true;
      loadLists();
    });
    // For tests and debugging: draw any GLB (an ArrayBuffer) as the page would, select a grasp.
    window.graspdViewer = { showGlb: (buffer, name) => showGlb(buffer, name), select, page };
    loadLists();
  }

  start();
})();
