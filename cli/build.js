// `diffpoints build <model> -o <out.dp> [--eps E] [--delta D] [--grid N]
//   [--curvature taubin|quadric] [--no-simplify] [--fit] [--neighbours 8|24] [--raw | --compress] [--levels N] [--workers N] [--tile-size S] [--node-dps N] [--json]`
// Writes the packed 13-byte encoding, with --raw the 62-byte records, with --compress the
// entropy-coded chunks (docs/FORMAT.md).
import { writeFile } from 'node:fs/promises';
import path from 'node:path';
import { parseArgs } from 'node:util';
import { callCore } from './core_node.js';
import { UsageError, openInputSource, parseNumber } from './args.js';

export const buildUsage =
  'diffpoints build <model> -o <out.dp> [--eps E] [--delta D] [--grid N] [--curvature taubin|quadric] [--no-simplify] [--fit] [--neighbours 8|24] [--raw | --compress] [--levels N] [--workers N] [--tile-size S] [--node-dps N] [--json]';

export async function buildCommand(argv) {
  const { values, positionals } = parseArgs({
    args: argv,
    allowPositionals: true,
    options: {
      output: { type: 'string', short: 'o' },
      eps: { type: 'string' },
      delta: { type: 'string' },
      grid: { type: 'string' },
      curvature: { type: 'string' },
      'no-simplify': { type: 'boolean', default: false },
      fit: { type: 'boolean', default: false },
      neighbours: { type: 'string' },
      raw: { type: 'boolean', default: false },
      compress: { type: 'boolean', default: false },
      levels: { type: 'string' },
      workers: { type: 'string' },
      'tile-size': { type: 'string' },
      'node-dps': { type: 'string' },
      json: { type: 'boolean', default: false },
    },
  });
  if (positionals.length !== 1) throw new UsageError(buildUsage);
  const model = positionals[0];
  if (values.raw && values.compress) throw new UsageError('--raw and --compress are two encodings: give one');
  const options = { raw: values.raw, compress: values.compress, simplify: !values['no-simplify'], fit: values.fit };
  if (values.neighbours !== undefined) {
    if (!['8', '24'].includes(values.neighbours)) throw new UsageError(`--neighbours must be 8 or 24, got '${values.neighbours}'`);
    options.neighbours = Number(values.neighbours);
  }
  if (values.eps !== undefined) options.eps = parseNumber('--eps', values.eps);
  if (values.delta !== undefined) options.delta = parseNumber('--delta', values.delta);
  // The hierarchy by default, as many levels as docs/HIERARCHY.md's rule gives (0 to the core).
  options.levels = values.levels === undefined ? 0 : parseNumber('--levels', values.levels, { integer: true });
  if (values.workers !== undefined) {
    options.workers = parseNumber('--workers', values.workers, { integer: true });
    if (options.workers < 1 || options.workers > 256) throw new UsageError(`--workers must be in [1, 256], got '${values.workers}'`);
  }
  if (values['tile-size'] !== undefined) {
    options.tileSize = parseNumber('--tile-size', values['tile-size']);
    if (!(options.tileSize > 0)) throw new UsageError(`--tile-size must be a positive number, got '${values['tile-size']}'`);
  }
  if (values['node-dps'] !== undefined) {
    options.nodeDps = parseNumber('--node-dps', values['node-dps'], { integer: true });
    if (!(options.nodeDps >= 1)) throw new UsageError(`--node-dps must be a positive integer, got '${values['node-dps']}'`);
  }
  if (values.grid !== undefined) options.grid = parseNumber('--grid', values.grid, { integer: true });
  if (values.curvature !== undefined) {
    if (!['taubin', 'quadric'].includes(values.curvature)) {
      throw new UsageError(`--curvature must be taubin or quadric, got '${values.curvature}'`);
    }
    options.curvature = values.curvature;
  }
  const out = values.output ?? path.basename(model).replace(/\.[^.]*$/, '') + '.dp';
  const source = await openInputSource(model);
  const showProgress = process.stderr.isTTY && !values.json;
  const progress = showProgress
    ? (stage, done, total) => process.stderr.write(`\r${stage} ${done}/${total}   `)
    : undefined;
  let result;
  try {
    result = await callCore('build', source, model, options, progress);
  } finally {
    source.close();
  }
  if (showProgress) process.stderr.write('\n');
  await writeFile(out, result.file);
  const report = { ...JSON.parse(result.report), output: out };
  if (values.json) {
    process.stdout.write(JSON.stringify(report) + '\n');
  } else {
    process.stdout.write(`${out}: ${report.dps} DPs from ${report.samples} samples, ${report.bytes} bytes (${report.bytes_per_dp.toFixed(2)} B/DP)\n`);
  }
}
