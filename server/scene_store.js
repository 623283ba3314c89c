// Where uploaded scenes live. A scene is one `.dp` file, addressed by the SHA-256 of its
// bytes, written once and never changed, so every implementation can be this small:
//
//   put(chunks)       chunks: an async iterable of Uint8Array. Resolves { id, created }
//                     once the bytes are durably stored under id (created false: they
//                     already were). If the iterable throws, nothing is stored and put
//                     rejects with that error — that is how the caller refuses a file
//                     it finds invalid halfway through.
//   stat(id)          { size } or null when there is no such scene (the `has` of it).
//   open(id, range)   a Readable of bytes [range.start, range.end] (inclusive).
//
// LocalSceneStore (a directory) is the default; S3SceneStore the path beyond one machine.
import path from 'node:path';

/** The store has no room for a new scene (a full disk, a quota): the upload answers 507. */
export class StoreFullError extends Error {}

/** A scene id: the full lowercase hex SHA-256, so it can only ever name a scene. */
export const SCENE_ID = /^[0-9a-f]{64}$/;

export function isSceneId(id) {
  return typeof id === 'string' && SCENE_ID.test(id);
}

/**
 * Opens the store a `--store` value names: `s3://bucket/prefix` for an S3-compatible
 * object store (settings in the environment, docs/SERVER.md), else a local directory.
 */
export async function openSceneStore(spec, { env = process.env } = {}) {
  if (spec.startsWith('s3://')) {
    const { S3SceneStore } = await import('./s3_scene_store.js');
    return S3SceneStore.fromUrl(spec, env);
  }
  const { LocalSceneStore } = await import('./local_scene_store.js');
  return LocalSceneStore.open(path.resolve(spec));
}
