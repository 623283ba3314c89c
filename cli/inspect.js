// `diffpoints inspect <file.dp> [--points] [--level K] [--json]`: the header as JSON (with a version-2
// file's levels and nodes); with --points, one JSON object per DP per line, decoded into world
// units: for a version-2 file what a viewer draws from the bytes present (each region's finest
// node whose children have not all arrived), each DP with its level; --level K prints level K
// alone. A version-2 file cut short says so on stderr. The output is JSON either way: --json
// is taken so that every command that prints results takes it.
import { parseArgs } from 'node:util';
import { callCore } from './core_node.js';
import { UsageError, readInput, parseNumber } from './args.js';

export const inspectUsage = 'diffpoints inspect <file.dp> [--points] [--level K] [--json]';

export async function inspectCommand(argv) {
  const { values, positionals } = parseArgs({
    args: argv,
    allowPositionals: true,
    options: { points: { type: 'boolean', default: false }, level: { type: 'string' }, json: { type: 'boolean', default: false } },
  });
  if (positionals.length !== 1) throw new UsageError(inspectUsage);
  const file = positionals[0];
  const bytes = await readInput(file);
  const result = values.level !== undefined
    ? await callCore('inspectLevel', bytes, file, parseNumber('--level', values.level, { integer: true }))
    : await callCore('inspect', bytes, file, values.points);
  if (result.incomplete) process.stderr.write(`${result.incomplete}\n`);
  process.stdout.write(result.header + '\n');
  if (values.points || values.level !== undefined) process.stdout.write(result.points);
}
