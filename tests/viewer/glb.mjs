// A small GLB shaped like the service's scene, written with what the page's own fallback
// writer does not use: an interleaved buffer view (byteStride), u32 indices, u8
// normalized COLOR_0, translation/rotation/scale nodes. The object is a grey square in
// the middle; grasp_1 is a red square on the left, grasp_2 a green one on the right.

// A unit square in the XY plane (glTF's view from +Z), two triangles.
const SQUARE = { pos: [-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0], idx: [0, 1, 2, 0, 2, 3] };

export function contractGlb() {
  const chunks = [];
  let length = 0;
  const view = (bytes, stride) => {
    const v = { buffer: 0, byteOffset: length, byteLength: bytes.byteLength };
    if (stride) v.byteStride = stride;
    chunks.push(Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength));
    length += (bytes.byteLength + 3) & ~3;
    if (bytes.byteLength % 4) chunks.push(Buffer.alloc(4 - (bytes.byteLength % 4)));
    return v;
  };
  // POSITION and NORMAL interleaved: 24 bytes per vertex.
  const inter = new Float32Array(4 * 6);
  for (let i = 0; i < 4; i++) inter.set([...SQUARE.pos.slice(3 * i, 3 * i + 3), 0, 0, 1], 6 * i);
  const colours = new Uint8Array([200, 200, 200, 255, 200, 200, 200, 255, 200, 200, 200, 255, 200, 200, 200, 255]);
  const bufferViews = [view(inter, 24), view(new Uint32Array(SQUARE.idx)), view(colours)];
  const accessors = [
    { bufferView: 0, byteOffset: 0, componentType: 5126, count: 4, type: 'VEC3', min: [-1, -1, 0], max: [1, 1, 0] },
    { bufferView: 0, byteOffset: 12, componentType: 5126, count: 4, type: 'VEC3' },
    { bufferView: 1, componentType: 5125, count: 6, type: 'SCALAR' },
    { bufferView: 2, componentType: 5121, normalized: true, count: 4, type: 'VEC4' },
  ];
  const prim = (material, withColour) => ({ attributes: { POSITION: 0, NORMAL: 1, ...(withColour ? { COLOR_0: 3 } : {}) }, indices: 2, mode: 4, material });
  const json = {
    asset: { version: '2.0', generator: 'graspd viewer test' },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [
      { name: 'object', children: [1, 2, 3] },
      { name: 'object_mesh', mesh: 0, scale: [0.5, 0.5, 0.5] },
      { name: 'grasp_1', extras: { rank: 1 }, translation: [-0.75, 0, 0.1], children: [4] },
      { name: 'grasp_2', extras: { rank: 2 }, translation: [0.75, 0, 0.1], rotation: [0, 0, 0.3826834, 0.9238795], children: [5] },
      { name: 'marker', mesh: 1, scale: [0.2, 0.2, 0.2] },
      { name: 'marker', mesh: 2, scale: [0.2, 0.2, 0.2] },
    ],
    meshes: [{ primitives: [prim(0, true)] }, { primitives: [prim(1)] }, { primitives: [prim(2)] }],
    materials: [
      { pbrMetallicRoughness: { baseColorFactor: [1, 1, 1, 1] } },
      { pbrMetallicRoughness: { baseColorFactor: [1, 0, 0, 1] } },
      { pbrMetallicRoughness: { baseColorFactor: [0, 1, 0, 1] } },
    ],
    accessors,
    bufferViews,
    buffers: [{ byteLength: length }],
  };
  let text = Buffer.from(JSON.stringify(json));
  text = Buffer.concat([text, Buffer.alloc((4 - (text.length % 4)) % 4, 0x20)]);
  const bin = Buffer.concat(chunks);
  const header = Buffer.alloc(12);
  header.write('glTF', 0); header.writeUInt32LE(2, 4); header.writeUInt32LE(12 + 8 + text.length + 8 + bin.length, 8);
  const chunk = (type, data) => { const h = Buffer.alloc(8); h.writeUInt32LE(data.length, 0); h.writeUInt32LE(type, 4); return Buffer.concat([h, data]); };
  return Buffer.concat([header, chunk(0x4e4f534a, text), chunk(0x004e4942, bin)]);
}
