// `diffpoints serve [--host 127.0.0.1] [--port 8080] [--store DIR|s3://bucket/prefix] [--max-upload-mb N] [--json]`
// Prints where it serves once listening (with --json: { url, host, port, store }, so a
// script that asked for --port 0 learns the port).
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { createAppServer } from '../server/app_server.js';
import { openSceneStore } from '../server/scene_store.js';
import { UsageError, parseNumber } from './args.js';

export const serveUsage = 'diffpoints serve [--host 127.0.0.1] [--port 8080] [--store DIR|s3://bucket/prefix] [--max-upload-mb 64] [--json]';

// Inside the checkout, so `npm start` from any directory finds the same scenes; the
// store writes its own .gitignore.
const DEFAULT_STORE = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', 'data', 'scenes');

export async function serveCommand(argv) {
  const { values, positionals } = parseArgs({
    args: argv,
    allowPositionals: true,
    options: {
      host: { type: 'string', default: '127.0.0.1' },
      port: { type: 'string', default: '8080' },
      store: { type: 'string', default: DEFAULT_STORE },
      'max-upload-mb': { type: 'string', default: '64' },
      json: { type: 'boolean', default: false },
    },
  });
  if (positionals.length) throw new UsageError(serveUsage);
  const port = parseNumber('--port', values.port, { integer: true });
  const maxUploadMb = parseNumber('--max-upload-mb', values['max-upload-mb']);
  if (!(maxUploadMb > 0)) throw new UsageError(`--max-upload-mb must be positive, got '${values['max-upload-mb']}'`);
  const store = await openSceneStore(values.store);
  const server = createAppServer({ store, maxUploadBytes: Math.round(maxUploadMb * 1024 * 1024) });
  await new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, values.host, resolve);
  });
  const { port: bound } = server.address();
  const url = `http://${values.host}:${bound}/`;
  if (values.json) process.stdout.write(JSON.stringify({ url, host: values.host, port: bound, store: store.description }) + '\n');
  else process.stdout.write(`diffpoints: serving ${url} (scenes in ${store.description})\n`);
  await new Promise((resolve) => {
    const stop = () => server.close(resolve);
    process.once('SIGINT', stop);
    process.once('SIGTERM', stop);
  });
}
