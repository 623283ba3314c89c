// The scene store as a local directory:
//
//   DIR/<id>.dp          complete scenes, content-addressed (id = SHA-256 of the bytes)
//   DIR/<id>.png         their thumbnails, where a sharer sent one
//   DIR/.incoming/*.part uploads in progress
//   DIR/.gitignore       `*`, so a store inside a checkout never shows up in git
//
// An upload is written to .incoming, fsynced, then hard-linked to its final name and the
// directory fsynced: link() is atomic and refuses to replace, so a scene file is either
// absent or complete, and of two identical uploads racing exactly one creates it. A crash
// leaves at most stray .part files, which are never served (their names are not ids) and
// are removed when the store is next opened.
import { createHash, randomUUID } from 'node:crypto';
import { createReadStream } from 'node:fs';
import { link, mkdir, open, readFile, readdir, rm, stat, unlink, writeFile } from 'node:fs/promises';
import path from 'node:path';
import { isSceneId } from './scene_store.js';

const INCOMING = '.incoming';

async function fsyncDir(dir) {
  const fh = await open(dir, 'r');
  try {
    await fh.sync();
  } finally {
    await fh.close();
  }
}

async function writeAll(fh, chunk) {
  for (let at = 0; at < chunk.length;) {
    const { bytesWritten } = await fh.write(chunk, at, chunk.length - at);
    at += bytesWritten;
  }
}

export class LocalSceneStore {
  /**
   * Creates the directory if need be and removes uploads a previous process left
   * unfinished — so one directory serves one server process at a time.
   */
  static async open(dir) {
    await mkdir(path.join(dir, INCOMING), { recursive: true });
    await writeFile(path.join(dir, '.gitignore'), '*\n');
    for (const name of await readdir(path.join(dir, INCOMING))) {
      await rm(path.join(dir, INCOMING, name), { force: true, recursive: true });
    }
    return new LocalSceneStore(dir);
  }

  constructor(dir) {
    this.dir = dir;
    this.description = dir;
  }

  fileOf(id) {
    if (!isSceneId(id)) throw new Error(`not a scene id: ${id}`);
    return path.join(this.dir, `${id}.dp`);
  }

  async put(chunks) {
    const temp = path.join(this.dir, INCOMING, `${randomUUID()}.part`);
    const hash = createHash('sha256');
    const fh = await open(temp, 'wx', 0o644);
    try {
      try {
        for await (const chunk of chunks) {
          hash.update(chunk);
          await writeAll(fh, chunk);
        }
        await fh.sync();
      } finally {
        await fh.close();
      }
      const id = hash.digest('hex');
      let created = true;
      await link(temp, this.fileOf(id)).catch((e) => {
        if (e.code !== 'EEXIST') throw e;
        created = false;
      });
      // Also for a duplicate: the upload that created the file may not have synced yet.
      await fsyncDir(this.dir);
      return { id, created };
    } finally {
      await unlink(temp).catch(() => {});
    }
  }

  async stat(id) {
    const info = await stat(this.fileOf(id)).catch((e) => {
      if (e.code === 'ENOENT') return null;
      throw e;
    });
    return info && info.isFile() ? { size: info.size } : null;
  }

  async open(id, { start, end }) {
    return createReadStream(this.fileOf(id), { start, end });
  }

  // A scene's thumbnail, DIR/<id>.png (server/scene_thumbnail.js): written once, the same
  // way as a scene (.incoming, fsync, link, which refuses to replace).
  async putThumbnail(id, bytes) {
    const file = this.fileOf(id).replace(/\.dp$/, '.png');
    const temp = path.join(this.dir, INCOMING, `${randomUUID()}.part`);
    try {
      await writeFile(temp, bytes, { flag: 'wx', flush: true });
      const created = await link(temp, file).then(() => true, (e) => {
        if (e.code !== 'EEXIST') throw e;
        return false;
      });
      await fsyncDir(this.dir);
      return { created };
    } finally {
      await unlink(temp).catch(() => {});
    }
  }

  async getThumbnail(id) {
    return readFile(this.fileOf(id).replace(/\.dp$/, '.png')).catch((e) => {
      if (e.code === 'ENOENT') return null;
      throw e;
    });
  }
}
