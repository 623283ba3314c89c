// The page's handle on the core worker: promises per request, progress callbacks,
// cancel (terminates the worker) and a fresh worker after a fatal error.
export class CoreClient {
  constructor(url = new URL('./core_worker.js', import.meta.url)) {
    this.url = url;
    this.nextId = 1;
    this.pending = new Map();
    this.start();
  }

  start() {
    this.worker = new Worker(this.url, { type: 'module' });
    this.ready = new Promise((resolve, reject) => {
      this.readyHandlers = { resolve, reject };
    });
    this.worker.onmessage = ({ data }) => this.receive(data);
    this.worker.onerror = (e) => this.fail(`the core worker failed: ${e.message ?? 'unknown error'}`);
  }

  receive(data) {
    if (data.type === 'ready') {
      this.threads = data.threads ?? 1; // the core's pool: what builds a model's tiles
      return this.readyHandlers.resolve(data.version);
    }
    if (data.fatal && data.id === undefined) return this.fail(data.message);
    const request = this.pending.get(data.id);
    if (!request) return;
    if (data.type === 'progress') return request.onProgress?.(data.stage, data.done, data.total);
    this.pending.delete(data.id);
    if (data.type === 'done') request.resolve(data);
    else request.reject(new Error(data.message));
    if (data.fatal) this.restart();
  }

  fail(message) {
    this.readyHandlers.reject(new Error(message));
    for (const r of this.pending.values()) r.reject(new Error(message));
    this.pending.clear();
    this.restart();
  }

  restart() {
    this.worker.terminate();
    this.start();
  }

  request(message, onProgress, transfer = []) {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, onProgress });
      this.worker.postMessage({ ...message, id }, transfer);
    });
  }

  /**
   * input: the file's bytes or a triangle mesh {position, index} (typed arrays), handed
   * over (transferred: the caller keeps no copy), or a File (the worker reads it in slices).
   * Resolves to {report, file, reference?} (reference: {position, normal, index,
   * doubleSided} when options.reference).
   */
  build(input, name, options, onProgress) {
    const buffers = input instanceof Blob ? [] : ArrayBuffer.isView(input) ? [input.buffer] : [input.position.buffer, input.index.buffer];
    return this.request({ type: 'build', input, name, options }, onProgress, [...new Set(buffers)]);
  }

  /** The model's reference geometry alone (bytes handed over). Resolves to {reference}. */
  reference(bytes, name) {
    return this.request({ type: 'reference', bytes, name }, undefined, [bytes.buffer]);
  }

  /** Each point's distance to its k-th nearest (position copied). Resolves to {distances}. */
  kthNeighbourDistances(position, k) {
    return this.request({ type: 'kthNeighbourDistances', position, k });
  }

  // Stops whatever runs now; its promise rejects with 'cancelled'.
  cancel() {
    for (const r of this.pending.values()) r.reject(new Error('cancelled'));
    this.pending.clear();
    this.restart();
  }
}
