// `diffpoints inspect <file.dp> [--points] [--json]`: the header as JSON; with --points, one
// JSON object per DP per line, decoded into world units. The output is JSON either way:
// --json is taken so that every command that prints results takes it.
import { parseArgs } from 'node:util';
import { callCore } from './core_node.js';
import { UsageError, readInput } from './args.js';

export const inspectUsage = 'diffpoints inspect <file.dp> [--points] [--json]';

export async function inspectCommand(argv) {
  const { values, positionals } = parseArgs({
    args: argv,
    allowPositionals: true,
    options: { points: { type: 'boolean', default: false }, json: { type: 'boolean', default: false } },
  });
  if (positionals.length !== 1) throw new UsageError(inspectUsage);
  const file = positionals[0];
  const bytes = await readInput(file);
  const result = await callCore('inspect', bytes, file, values.points);
  process.stdout.write(result.header + '\n');
  if (values.points) process.stdout.write(result.points);
}
