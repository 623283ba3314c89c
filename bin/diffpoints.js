#!/usr/bin/env node
// The diffpoints command line: the same WebAssembly core as the browser.
import { buildCommand, buildUsage } from '../cli/build.js';
import { inspectCommand, inspectUsage } from '../cli/inspect.js';
import { serveCommand, serveUsage } from '../cli/serve.js';
import { renderCommand, renderUsage } from '../cli/render.js';
import { compareCommand, compareUsage } from '../cli/compare.js';
import { UsageError } from '../cli/args.js';

const commands = {
  build: { run: buildCommand, usage: buildUsage, what: 'builds the DPs of a model (.obj .ply .off .stl .bpt) into a .dp file' },
  inspect: { run: inspectCommand, usage: inspectUsage, what: 'prints a .dp file\'s header and, with --points, every DP, as JSON lines' },
  serve: { run: serveCommand, usage: serveUsage, what: 'serves the app and its shared scenes over HTTP' },
  render: { run: renderCommand, usage: renderUsage, what: 'draws a .dp file, a model or an analytic scene into a PNG (headless Chromium)' },
  compare: { run: compareCommand, usage: compareUsage, what: 'measures an image against a reference render (PSNR, SSIM, holes)' },
};
const usage = ['usage: diffpoints <command> [options]   (diffpoints <command> --help)', '',
  ...Object.entries(commands).map(([name, c]) => `  ${name.padEnd(8)} ${c.what}`)].join('\n');
const isHelp = (a) => a === '--help' || a === '-h';
const firstLine = (e) => (e && e.message ? e.message.split('\n')[0] : String(e));

// Anything that escapes a command is one line on stderr: node's own report quotes the
// source line of the throw, and the core's Emscripten glue is one 56 KB line.
function fatal(e) {
  process.stderr.write(`diffpoints: ${firstLine(e)}\n`);
  process.exit(1);
}
process.on('uncaughtException', fatal);
process.on('unhandledRejection', fatal);
// A reader that stops early (`| head`) closes the pipe: stop quietly, as Unix tools do.
process.stdout.on('error', (e) => (e.code === 'EPIPE' ? process.exit(0) : fatal(e)));

async function main(argv) {
  const [name, ...rest] = argv;
  if (isHelp(name) || name === 'help') {
    const c = commands[rest[0]];
    process.stdout.write(c ? `usage: ${c.usage}\n${c.what}\n` : `${usage}\n`);
    return 0;
  }
  const command = commands[name];
  if (!command) {
    process.stderr.write((name ? `diffpoints: unknown command '${name}'\n` : '') + usage + '\n');
    return 2;
  }
  const options = rest.includes('--') ? rest.slice(0, rest.indexOf('--')) : rest;
  if (options.some(isHelp)) {
    process.stdout.write(`usage: ${command.usage}\n${command.what}\n`);
    return 0;
  }
  try {
    await command.run(rest);
    return 0;
  } catch (e) {
    process.stderr.write(`diffpoints ${name}: ${firstLine(e)}\n`);
    return e instanceof UsageError || e.code === 'ERR_PARSE_ARGS_UNKNOWN_OPTION' ? 2 : 1;
  }
}

process.exitCode = await main(process.argv.slice(2));
