// Static files of the app: URL prefixes mapped onto repository folders, with MIME types
// (application/wasm for streaming compilation), compressed text assets, revalidation by
// ETag, and no way out of those folders: a mount may serve only an allow-list of its files,
// and a symlink that leads out of its folder is not followed.
import { createReadStream } from 'node:fs';
import { realpath, stat } from 'node:fs/promises';
import path from 'node:path';
import { pipeline } from 'node:stream';
import { COMPRESSIBLE, pickEncoding } from './compression.js';
import { noneMatchHit } from './http_headers.js';

export const MIME_TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json',
  '.wasm': 'application/wasm',
  '.glsl': 'text/plain; charset=utf-8',
  '.vert': 'text/plain; charset=utf-8',
  '.frag': 'text/plain; charset=utf-8',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
  '.dp': 'application/octet-stream',
  '.bpt': 'text/plain; charset=utf-8',
  '.obj': 'text/plain; charset=utf-8',
};

// mounts: [['/wasm/', '/abs/build/wasm', allow?], ['/', '/abs/web'], ...], longest prefix
// first; `allow(rel)`, if given, says which files of the folder are served ('a/b.js',
// relative, normalised). urlPath is the request's path, still percent-encoded.
// Returns { file, dir } (dir: the mount's folder) or null.
export function resolveStatic(mounts, urlPath) {
  let decoded;
  try {
    decoded = decodeURIComponent(urlPath);
  } catch {
    return null;
  }
  // A backslash is an ordinary byte on POSIX but a separator to some clients and tools:
  // no file of the app has one, so it can only be an attempt at confusion.
  if (decoded.includes('\0') || decoded.includes('\\')) return null;
  for (const [prefix, dir, allow] of mounts) {
    if (!decoded.startsWith(prefix)) continue;
    const rest = decoded.slice(prefix.length) || 'index.html';
    const file = path.resolve(dir, '.' + path.posix.normalize('/' + rest));
    if (file !== dir && !file.startsWith(dir + path.sep)) return null;
    if (allow && !allow(path.relative(dir, file).split(path.sep).join('/'))) return null;
    return { file, dir };
  }
  return null;
}

// Whether `file`, symlinks resolved, still lies inside `dir` (symlinks resolved too).
async function staysInside(file, dir) {
  const [realFile, realDir] = await Promise.all([realpath(file), realpath(dir)]).catch(() => [null, null]);
  return realFile !== null && realFile.startsWith(realDir + path.sep);
}

/** Serves GET/HEAD of a static file; false when there is none at that path. */
export async function serveStatic(mounts, urlPath, req, res, cache) {
  const found = resolveStatic(mounts, urlPath);
  const info = found && (await stat(found.file).catch(() => null));
  if (!info || !info.isFile() || !(await staysInside(found.file, found.dir))) return false;
  const { file } = found;
  const ext = path.extname(file).toLowerCase();
  // Weak: the same tag covers every encoding of this version of the file.
  const etag = `W/"${info.size.toString(16)}-${Math.floor(info.mtimeMs).toString(16)}"`;
  const headers = {
    'Content-Type': MIME_TYPES[ext] ?? 'application/octet-stream',
    'Cache-Control': 'no-cache', // rebuilt in place: revalidate, which costs a 304
    ETag: etag,
  };
  const compressible = COMPRESSIBLE.has(ext) && cache.accepts(info);
  if (compressible) headers.Vary = 'Accept-Encoding';
  if (noneMatchHit(req.headers['if-none-match'], etag)) {
    res.writeHead(304, headers).end();
    return true;
  }
  const encoding = compressible ? pickEncoding(req.headers['accept-encoding']) : null;
  if (encoding) {
    const body = await cache.get(file, info, encoding);
    res.writeHead(200, { ...headers, 'Content-Encoding': encoding, 'Content-Length': body.length });
    res.end(req.method === 'HEAD' ? undefined : body);
    return true;
  }
  res.writeHead(200, { ...headers, 'Content-Length': info.size });
  if (req.method === 'HEAD') res.end();
  else pipeline(createReadStream(file), res, () => {}); // a client gone mid-file is not an error here
  return true;
}
