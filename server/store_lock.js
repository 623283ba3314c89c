// One server process a local store: a lock on the store directory, held as a listening
// Unix socket in Linux's abstract namespace, named by the directory's device and inode.
// The kernel releases it when the process ends, however it ends (kill -9 too), so there is
// no stale lock to guess about, and two spellings of one directory (symlinks, relative
// paths) name the same lock. A second process asks the holder for its pid, to say who.
// Limits: one host and one network namespace (containers sharing a directory across
// namespaces do not see each other's lock); on other platforms there is no lock.
import net from 'node:net';
import { stat } from 'node:fs/promises';

export class StoreLockedError extends Error {}

const holderPid = (name) => new Promise((resolve) => {
  const socket = net.connect(name);
  let text = '';
  socket.setEncoding('utf8');
  socket.on('data', (d) => (text += d));
  socket.on('end', () => resolve(Number.parseInt(text, 10) || null));
  socket.on('error', () => resolve(null));
});

function listen(name) {
  return new Promise((resolve, reject) => {
    const server = net.createServer((socket) => socket.end(`${process.pid}\n`));
    server.once('error', reject);
    server.listen(name, () => resolve(server));
  });
}

/**
 * Locks `dir` for this process; resolves { release() }. Rejects with StoreLockedError when
 * another process (or another store in this one) holds it.
 */
export async function lockStore(dir) {
  if (process.platform !== 'linux') return { release() {} };
  const { dev, ino } = await stat(dir);
  const name = `\0diffpoints-store-${dev}-${ino}`;
  for (let attempt = 0; ; attempt++) {
    try {
      const server = await listen(name);
      server.unref(); // the lock must not keep an otherwise finished process alive
      return { release: () => server.close() };
    } catch (e) {
      if (e.code !== 'EADDRINUSE') throw e;
      const pid = await holderPid(name);
      // No answer: the holder ended between the two calls; try once more.
      if (pid === null && attempt === 0) continue;
      throw new StoreLockedError(`the store ${dir} is in use by another diffpoints serve${pid ? ` (pid ${pid})` : ''}; `
        + 'a local store serves one process at a time (several servers can share an s3:// store)');
    }
  }
}
