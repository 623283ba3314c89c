// Nodes of a version-2 scene fetched by HTTP Range (GET /scenes/<id>.dp answers single byte
// ranges, server/scene_download.js), in the order the view wants them (web/lod/view_cut.js:
// visible, coarse and near first), while the plain download goes on in file order. Nodes
// next to each other in the file and both wanted go in one request. A server that ignores
// ranges (200) leaves it to the plain download; one that cannot satisfy a range (416, or a
// body that is not the range asked for) is an error: said once, and the coarser nodes stay.
import { decodeNodeBytes } from '../../format/dp_hierarchy_decoder.js';

export const RANGE_BYTES = 1 << 18; // the most one request asks for, a few nodes
export const CONCURRENCY = 4;

export class NodeFetcher {
  /**
   * url: the scene's; header: its version-2 header; present(i): whether node i is in.
   * hooks: onNodes([{ index, node, dps }]), onError(message).
   */
  constructor(url, header, present, hooks) {
    this.url = url;
    this.header = header;
    this.present = present;
    this.hooks = hooks;
    this.inFlight = new Set();
    this.failed = new Set();
    this.requests = 0;
    this.stopped = false;
    this._told = false;
    this._active = 0;
    this._controller = new AbortController();
  }

  /** The view's wanted nodes, most wanted first: fetches start for those not yet asked for. */
  want(wanted) {
    if (this.stopped) return;
    const nodes = this.header.nodes;
    const open = (i) => !this.present(i) && !this.inFlight.has(i) && !this.failed.has(i);
    const wantedSet = new Set(wanted);
    for (const i of wanted) {
      if (this._active >= CONCURRENCY) return;
      if (!open(i) || nodes[i].bytes === 0) continue;
      // this node and the wanted ones after it in the file, up to RANGE_BYTES
      const run = [i];
      for (let j = i + 1; j < nodes.length && wantedSet.has(j) && open(j); j++) {
        if (nodes[j].offset + nodes[j].bytes - nodes[i].offset > RANGE_BYTES) break;
        run.push(j);
      }
      this._fetch(run);
    }
  }

  stop() {
    this.stopped = true;
    this._controller.abort();
  }

  async _fetch(run) {
    const nodes = this.header.nodes, first = nodes[run[0]], last = nodes[run[run.length - 1]];
    const start = first.offset, end = last.offset + last.bytes - 1;
    for (const i of run) this.inFlight.add(i);
    this._active++;
    this.requests++;
    try {
      const res = await fetch(this.url, { headers: { Range: `bytes=${start}-${end}` }, signal: this._controller.signal });
      if (res.status === 200) {
        // ranges ignored: the plain download brings these nodes in file order
        res.body?.cancel();
        this.stopped = true;
        return;
      }
      const bytes = new Uint8Array(await res.arrayBuffer());
      const range = res.headers.get('content-range') ?? '';
      if (res.status !== 206 || bytes.length !== end - start + 1 || !range.startsWith(`bytes ${start}-${end}/`)) {
        throw new Error(`HTTP ${res.status} for bytes ${start}-${end}${range ? ` (${range})` : ''}`);
      }
      const got = [];
      for (const i of run) {
        const n = nodes[i];
        got.push({ index: i, node: n, dps: n.dpCount ? decodeNodeBytes(this.header, n, bytes.subarray(n.offset - start, n.offset - start + n.bytes)) : null });
      }
      this.hooks.onNodes(got);
    } catch (e) {
      if (this._controller.signal.aborted) return;
      for (const i of run) this.failed.add(i);
      if (!this._told) this.hooks.onError(`could not fetch nodes ${run.join(', ')} of ${this.url}: ${e.message}; the coarser level stays on screen`);
      this._told = true;
    } finally {
      for (const i of run) this.inFlight.delete(i);
      this._active--;
    }
  }
}
