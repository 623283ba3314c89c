// The scene store as a local directory:
//
//   DIR/<id>.dp                        complete scenes, content-addressed (id = SHA-256 of the bytes)
//   DIR/<id>.png                       their thumbnails, where a sharer sent one
//   DIR/.incoming/<pid>-<random>.part  uploads in progress, named by the process writing them
//   DIR/.gitignore                     `*`, so a store inside a checkout never shows up in git
//
// An upload is written to .incoming, fsynced, then hard-linked to its final name and the
// directory fsynced: link() is atomic and refuses to replace, so a scene file is either
// absent or complete, and of two identical uploads racing exactly one creates it. A crash
// leaves at most stray .part files, which are never served (their names are not ids) and
// are removed by the next process to open the store. The directory is locked
// (server/store_lock.js): a second process on it is refused, not let loose on the first
// one's uploads.
//
// Uploads up to `memoryBytes` are hashed in memory before anything is written, so one that
// is already stored is answered from the store without writing; a larger one streams to
// its .part file. When the disk is full the upload is still read to its end and hashed: a
// scene already stored is answered as such, any other refused (StoreFullError, 507).
import { createHash, randomBytes } from 'node:crypto';
import { createReadStream } from 'node:fs';
import { link, mkdir, open, readFile, readdir, rm, stat, unlink, writeFile } from 'node:fs/promises';
import path from 'node:path';
import { StoreFullError, isSceneId } from './scene_store.js';
import { lockStore } from './store_lock.js';

const INCOMING = '.incoming';
export const DEFAULT_MEMORY_BYTES = 1 << 20;
const OUT_OF_SPACE = new Set(['ENOSPC', 'EDQUOT']);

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

// A new .part file's path: named by this process, so another process never takes it for
// a stray (inProgressElsewhere below).
const partFile = (incoming) => path.join(incoming, `${process.pid}-${randomBytes(8).toString('hex')}.part`);

// Whether a .part file may belong to an upload still in progress: one named by another
// process that is alive. Anything else in .incoming is a leftover.
function inProgressElsewhere(name) {
  const m = /^(\d+)-[0-9a-f]+\.part$/.exec(name);
  if (!m || Number(m[1]) === process.pid) return false;
  try {
    process.kill(Number(m[1]), 0);
    return true;
  } catch (e) {
    return e.code === 'EPERM'; // alive, someone else's
  }
}

// One upload's bytes on their way in: in memory up to a bound, then in a .part file. A
// full disk is remembered (`full`), not thrown, and the bytes after it are dropped.
class Spool {
  constructor(incoming, memoryBytes) {
    this.incoming = incoming;
    this.memoryBytes = memoryBytes;
    this.chunks = [];
    this.bytes = 0;
    this.temp = null;
    this.fh = null;
    this.full = null;
  }

  get inMemory() {
    return this.temp === null && this.full === null;
  }

  async add(chunk) {
    if (this.full) return;
    if (this.inMemory && this.bytes + chunk.length <= this.memoryBytes) {
      this.chunks.push(chunk);
      this.bytes += chunk.length;
      return;
    }
    await this.guard(async () => {
      await this.spill();
      await writeAll(this.fh, chunk);
    });
  }

  async spill() {
    if (this.temp) return;
    this.temp = partFile(this.incoming);
    this.fh = await open(this.temp, 'wx', 0o644);
    for (const chunk of this.chunks) await writeAll(this.fh, chunk);
    this.chunks = [];
  }

  /** Links the bytes, synced, to `file`: true if created, false if it existed, undefined if the disk is full. */
  async commit(file) {
    if (this.full) return undefined;
    let created;
    await this.guard(async () => {
      await this.spill();
      await this.fh.sync();
      await this.close();
      created = await link(this.temp, file).then(() => true, (e) => {
        if (e.code === 'EEXIST') return false;
        throw e;
      });
    });
    return created;
  }

  async guard(step) {
    try {
      await step();
    } catch (e) {
      if (!OUT_OF_SPACE.has(e.code)) throw e;
      this.full = e;
      await this.discard(); // give the space back at once
    }
  }

  async close() {
    const fh = this.fh;
    this.fh = null;
    await fh?.close();
  }

  async discard() {
    this.chunks = [];
    await this.close().catch(() => {});
    if (this.temp) await unlink(this.temp).catch(() => {});
  }
}

export class LocalSceneStore {
  /**
   * Creates the directory if need be, locks it for this process, and removes what earlier
   * processes left in .incoming. `memoryBytes`: the largest upload hashed in memory first.
   */
  static async open(dir, { memoryBytes = DEFAULT_MEMORY_BYTES } = {}) {
    const incoming = path.join(dir, INCOMING);
    await mkdir(incoming, { recursive: true });
    const lock = await lockStore(dir);
    try {
      for (const name of await readdir(incoming)) {
        if (!inProgressElsewhere(name)) await rm(path.join(incoming, name), { force: true, recursive: true });
      }
      await writeFile(path.join(dir, '.gitignore'), '*\n', { flag: 'wx' }).catch((e) => {
        if (e.code !== 'EEXIST') throw e;
      });
    } catch (e) {
      lock.release();
      throw e;
    }
    return new LocalSceneStore(dir, lock, memoryBytes);
  }

  constructor(dir, lock, memoryBytes) {
    this.dir = dir;
    this.lock = lock;
    this.memoryBytes = memoryBytes;
    this.description = dir;
  }

  /** Releases the directory's lock. */
  close() {
    this.lock.release();
  }

  fileOf(id) {
    if (!isSceneId(id)) throw new Error(`not a scene id: ${id}`);
    return path.join(this.dir, `${id}.dp`);
  }

  async put(chunks) {
    const hash = createHash('sha256');
    const spool = new Spool(path.join(this.dir, INCOMING), this.memoryBytes);
    try {
      for await (const chunk of chunks) {
        hash.update(chunk);
        await spool.add(chunk);
      }
      const id = hash.digest('hex');
      // Known already: nothing to write. (Also for a duplicate: the upload that created
      // the file may not have synced the directory yet, hence the fsync.)
      const stored = async () => {
        if (!(await this.stat(id))) return false;
        await fsyncDir(this.dir);
        return true;
      };
      if ((spool.inMemory || spool.full) && (await stored())) return { id, created: false };
      const created = await spool.commit(this.fileOf(id));
      if (created === undefined) {
        if (await stored()) return { id, created: false };
        throw new StoreFullError(`the scene store has no space left (${spool.full.code}); new scenes cannot be stored until space is freed`);
      }
      await fsyncDir(this.dir);
      return { id, created };
    } finally {
      await spool.discard();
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
    const temp = partFile(path.join(this.dir, INCOMING));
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
