#!/usr/bin/env node
// Real Draco files for the app's tests (tests/app_draco.test.js), made from
// tests/fixtures/models/spot.obj with real encoders:
//   tests/fixtures/spot.drc        a bare Draco mesh (draco3d's encoder: edgebreaker,
//                                  positions quantised to 16 bits, texture coordinates to 12)
//   tests/fixtures/spot-draco.glb  a glTF binary whose mesh is KHR_draco_mesh_compression
//                                  (glTF Transform with draco3d's encoder, same settings)
// Both carry the texture coordinates, so vertices are split at UV seams as exporters write
// them (3,225 points for spot's 2,930 positions); the app welds them back by position.
//
//   node scripts/make_draco_fixtures.js [--out DIR]      (default tests/fixtures)
//
// The files are committed; running this again writes the same bytes.
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import draco3d from 'draco3d';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
export const SPOT_OBJ = path.join(root, 'tests', 'fixtures', 'models', 'spot.obj');
export const FIXTURES = path.join(root, 'tests', 'fixtures');
const QUANT = { position: 16, texcoord: 12 };

/**
 * An OBJ with positions and texture coordinates (`f v/vt …`) as glTF wants it: one vertex
 * a distinct (position, texcoord) pair, triangles fanned. Returns { position, texcoord,
 * index, positions (the OBJ's own vertex count) }.
 */
export function objToSplitMesh(text) {
  const v = [], vt = [], key = new Map(), position = [], texcoord = [], index = [];
  for (const raw of text.split('\n')) {
    const p = raw.trim().split(/\s+/);
    if (p[0] === 'v') v.push([Number(p[1]), Number(p[2]), Number(p[3])]);
    else if (p[0] === 'vt') vt.push([Number(p[1]), Number(p[2])]);
    else if (p[0] === 'f') {
      const corners = p.slice(1).map((c) => {
        const [a, b] = c.split('/');
        const iv = Number(a) < 0 ? v.length + Number(a) : Number(a) - 1;
        const it = b ? (Number(b) < 0 ? vt.length + Number(b) : Number(b) - 1) : -1;
        const k = `${iv}/${it}`;
        let j = key.get(k);
        if (j === undefined) {
          j = position.length / 3;
          key.set(k, j);
          position.push(...v[iv]);
          texcoord.push(...(it >= 0 ? vt[it] : [0, 0]));
        }
        return j;
      });
      for (let k = 1; k + 1 < corners.length; k++) index.push(corners[0], corners[k], corners[k + 1]);
    }
  }
  return {
    position: new Float32Array(position), texcoord: new Float32Array(texcoord), index: new Uint32Array(index),
    positions: v.length,
  };
}

let encoderModule = null;
export async function dracoEncoder() {
  encoderModule ??= await draco3d.createEncoderModule({});
  return encoderModule;
}

/** { position, texcoord?, index? } → .drc bytes (a point cloud where there is no index). */
export async function encodeDRC(mesh, { quant = QUANT } = {}) {
  const M = await dracoEncoder();
  const encoder = new M.Encoder();
  const out = new M.DracoInt8Array();
  const n = mesh.position.length / 3;
  let geometry, builder, len;
  try {
    encoder.SetAttributeQuantization(M.POSITION, quant.position);
    encoder.SetAttributeQuantization(M.TEX_COORD, quant.texcoord);
    if (mesh.index) {
      builder = new M.MeshBuilder();
      geometry = new M.Mesh();
      builder.AddFacesToMesh(geometry, mesh.index.length / 3, mesh.index);
      builder.AddFloatAttributeToMesh(geometry, M.POSITION, n, 3, mesh.position);
      if (mesh.texcoord) builder.AddFloatAttributeToMesh(geometry, M.TEX_COORD, n, 2, mesh.texcoord);
      encoder.SetEncodingMethod(M.MESH_EDGEBREAKER_ENCODING);
      len = encoder.EncodeMeshToDracoBuffer(geometry, out);
    } else {
      builder = new M.PointCloudBuilder();
      geometry = new M.PointCloud();
      builder.AddFloatAttribute(geometry, M.POSITION, n, 3, mesh.position);
      len = encoder.EncodePointCloudToDracoBuffer(geometry, false, out);
    }
    if (!(len > 0)) throw new Error('the Draco encoder failed');
    const bytes = new Uint8Array(len);
    for (let i = 0; i < len; i++) bytes[i] = out.GetValue(i) & 0xff;
    return bytes;
  } finally {
    M.destroy(out);
    if (geometry) M.destroy(geometry);
    if (builder) M.destroy(builder);
    M.destroy(encoder);
  }
}

/** { position, texcoord, index } → a GLB with one KHR_draco_mesh_compression primitive. */
export async function encodeDracoGLB(mesh, { quant = QUANT, name = 'spot' } = {}) {
  const { Document, NodeIO } = await import('@gltf-transform/core');
  const { KHRDracoMeshCompression } = await import('@gltf-transform/extensions');
  const doc = new Document();
  doc.getRoot().getAsset().generator = 'diffpoints scripts/make_draco_fixtures.js (glTF Transform, draco3d)';
  const buffer = doc.createBuffer();
  const prim = doc.createPrimitive()
    .setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(mesh.position).setBuffer(buffer))
    .setAttribute('TEXCOORD_0', doc.createAccessor().setType('VEC2').setArray(mesh.texcoord).setBuffer(buffer))
    .setIndices(doc.createAccessor().setType('SCALAR').setArray(mesh.index).setBuffer(buffer));
  const node = doc.createNode(name).setMesh(doc.createMesh(name).addPrimitive(prim));
  doc.getRoot().setDefaultScene(doc.createScene().addChild(node));
  doc.createExtension(KHRDracoMeshCompression).setRequired(true).setEncoderOptions({
    method: KHRDracoMeshCompression.EncoderMethod.EDGEBREAKER,
    quantizationBits: { POSITION: quant.position, TEXCOORD: quant.texcoord },
  });
  const io = new NodeIO().registerExtensions([KHRDracoMeshCompression]).registerDependencies({
    'draco3d.encoder': await dracoEncoder(),
    'draco3d.decoder': await draco3d.createDecoderModule({}),
  });
  return io.writeBinary(doc);
}

async function main() {
  const { values } = parseArgs({ options: { out: { type: 'string', default: FIXTURES } } });
  mkdirSync(values.out, { recursive: true });
  const mesh = objToSplitMesh(readFileSync(SPOT_OBJ, 'utf8'));
  const drc = await encodeDRC(mesh);
  const glb = await encodeDracoGLB(mesh);
  writeFileSync(path.join(values.out, 'spot.drc'), drc);
  writeFileSync(path.join(values.out, 'spot-draco.glb'), glb);
  process.stdout.write(`spot.obj: ${mesh.positions} positions, ${mesh.position.length / 3} (position, uv) vertices, ${mesh.index.length / 3} triangles\n` +
    `${path.join(values.out, 'spot.drc')}: ${drc.length} bytes\n${path.join(values.out, 'spot-draco.glb')}: ${glb.length} bytes\n`);
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  main().catch((e) => {
    process.stderr.write(`${e.stack || e}\n`);
    process.exit(1);
  });
}
