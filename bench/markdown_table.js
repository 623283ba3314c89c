// A table as GitHub markdown, for the benches' --markdown: the docs paste it as printed.
// columns: [{ title, right? }]; rows: arrays of cells (strings or numbers, printed as is).
export function markdownTable(columns, rows) {
  const line = (cells) => `| ${cells.join(' | ')} |`;
  return [line(columns.map((c) => c.title)), line(columns.map((c) => (c.right ? '---:' : '---'))), ...rows.map(line)].join('\n') + '\n';
}

/** 12345.6 → '12,346' (digits after the point as asked). */
export const fmtNumber = (x, digits = 0) => Number(x).toLocaleString('en-US', { minimumFractionDigits: digits, maximumFractionDigits: digits });
