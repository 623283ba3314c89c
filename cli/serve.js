// `diffpoints serve [--host 127.0.0.1] [--port 8080] [--store DIR|s3://bucket/prefix] [--max-upload-mb N]
//   [--upload-budget-mb N] [--upload-timeout-s N] [--min-upload-rate-kb N] [--json]`
// Prints where it serves once listening (with --json: { url, host, port, store }, so a
// script that asked for --port 0 learns the port).
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { UPLOAD_DEFAULTS, createAppServer } from '../server/app_server.js';
import { openSceneStore } from '../server/scene_store.js';
import { UsageError, parseNumber } from './args.js';

export const serveUsage = 'diffpoints serve [--host 127.0.0.1] [--port 8080] [--store DIR|s3://bucket/prefix] [--max-upload-mb 64] '
  + '[--upload-budget-mb 256] [--upload-timeout-s 300] [--min-upload-rate-kb 4] [--json]';

// Inside the checkout, so `npm start` from any directory finds the same scenes; the
// store writes its own .gitignore.
const DEFAULT_STORE = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', 'data', 'scenes');
const MiB = 1024 * 1024;

function positive(flag, text) {
  const value = parseNumber(flag, text);
  if (!(value > 0)) throw new UsageError(`${flag} must be positive, got '${text}'`);
  return value;
}

export async function serveCommand(argv) {
  const { values, positionals } = parseArgs({
    args: argv,
    allowPositionals: true,
    options: {
      host: { type: 'string', default: '127.0.0.1' },
      port: { type: 'string', default: '8080' },
      store: { type: 'string', default: DEFAULT_STORE },
      'max-upload-mb': { type: 'string', default: '64' },
      'upload-budget-mb': { type: 'string', default: String(UPLOAD_DEFAULTS.uploadBudgetBytes / MiB) },
      'upload-timeout-s': { type: 'string', default: String(UPLOAD_DEFAULTS.uploadTimeoutMs / 1000) },
      'min-upload-rate-kb': { type: 'string', default: String(UPLOAD_DEFAULTS.minUploadBytesPerSecond / 1024) },
      json: { type: 'boolean', default: false },
    },
  });
  if (positionals.length) throw new UsageError(serveUsage);
  const port = parseNumber('--port', values.port, { integer: true });
  const maxUploadMb = positive('--max-upload-mb', values['max-upload-mb']);
  const budgetMb = positive('--upload-budget-mb', values['upload-budget-mb']);
  if (budgetMb < maxUploadMb) throw new UsageError(`--upload-budget-mb (${budgetMb}) must be at least --max-upload-mb (${maxUploadMb})`);
  const timeoutS = positive('--upload-timeout-s', values['upload-timeout-s']);
  const minRateKb = parseNumber('--min-upload-rate-kb', values['min-upload-rate-kb']);
  if (!(minRateKb >= 0)) throw new UsageError(`--min-upload-rate-kb must be 0 or more, got '${values['min-upload-rate-kb']}'`);
  const store = await openSceneStore(values.store);
  const server = createAppServer({
    store,
    maxUploadBytes: Math.round(maxUploadMb * MiB),
    uploadBudgetBytes: Math.round(budgetMb * MiB),
    uploadTimeoutMs: Math.round(timeoutS * 1000),
    minUploadBytesPerSecond: Math.round(minRateKb * 1024),
  });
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
