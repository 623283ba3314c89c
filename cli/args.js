// Shared helpers for the command-line front end: usage errors, input files, numbers.
import { readFile, stat } from 'node:fs/promises';
import { closeSync, fstatSync, openSync, readSync } from 'node:fs';

export class UsageError extends Error {}

async function checkInput(file) {
  let info;
  try {
    info = await stat(file);
  } catch {
    throw new Error(`${file}: cannot read (no such file)`);
  }
  if (!info.isFile()) throw new Error(`${file}: not a regular file`);
  if (info.size === 0) throw new Error(`${file}: file is empty`);
}

export async function readInput(file) {
  await checkInput(file);
  const bytes = await readFile(file);
  if (bytes.length === 0) throw new Error(`${file}: file is empty`);
  return bytes;
}

/**
 * The file as the core's source, read a slice at a time (wasm_api.cpp's JsByteSource): a big
 * model is never in memory whole. { size, read(offset, length) → Buffer, close() }.
 */
export async function openInputSource(file) {
  await checkInput(file);
  const fd = openSync(file, 'r');
  const size = fstatSync(fd).size;
  return {
    size,
    read(offset, length) {
      const out = Buffer.allocUnsafe(length);
      for (let done = 0; done < length;) {
        const n = readSync(fd, out, done, length - done, offset + done);
        if (n === 0) return out.subarray(0, done); // the file shrank: the core says so
        done += n;
      }
      return out;
    },
    close: () => closeSync(fd),
  };
}

export function parseNumber(flag, text, { integer = false } = {}) {
  const value = Number(text);
  if (text.trim() === '' || !Number.isFinite(value) || (integer && !Number.isInteger(value))) {
    throw new UsageError(`${flag} needs ${integer ? 'an integer' : 'a number'}, got '${text}'`);
  }
  return value;
}
