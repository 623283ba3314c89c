// The body of an upload as chunks, within the server's limits: its size (413), the
// in-flight budget (503, server/upload_budget.js), and its pace (408): the whole body
// within `timeoutMs`, and at least `minBytesPerSecond` in every `windowMs`, so a stalled or
// trickling upload lets go of what it holds. Read with read() rather than an async
// iterator so that a refusal stops the reading without destroying the socket the answer
// still has to go out on.

export class UploadRefusal extends Error {
  constructor(status, message, headers = {}) {
    super(message);
    this.status = status;
    this.headers = headers;
  }
}

export const RETRY_AFTER_S = 5;

export const overBudget = () =>
  new UploadRefusal(503, 'the server is busy with other uploads; try again shortly', { 'Retry-After': String(RETRY_AFTER_S) });

/**
 * Yields the chunks of `req`; throws UploadRefusal past a limit, or the request's error if
 * the client goes away. `held.bytes` is what this upload has taken from `limits.budget`
 * (the caller gives it back once the store is done with the bytes).
 */
export async function* uploadBody(req, limits, held) {
  const { maxBytes, budget, timeoutMs, minBytesPerSecond, windowMs } = limits;
  const started = Date.now();
  let received = 0;
  let windowStart = started;
  let windowBytes = 0;
  let refusal = null;
  let wake = () => {};
  const pace = setInterval(() => {
    const now = Date.now();
    if (now - started > timeoutMs) {
      refusal = new UploadRefusal(408, `the upload took longer than ${timeoutMs / 1000} s`);
    } else if (now - windowStart >= windowMs) {
      if (windowBytes < (minBytesPerSecond * (now - windowStart)) / 1000) {
        refusal = new UploadRefusal(408, `the upload was slower than ${minBytesPerSecond / 1024} KiB/s`);
      }
      windowStart = now;
      windowBytes = 0;
    }
    if (refusal) wake();
  }, Math.min(windowMs, 1000));
  try {
    for (;;) {
      if (refusal) throw refusal;
      const chunk = req.read();
      if (chunk !== null) {
        received += chunk.length;
        windowBytes += chunk.length;
        if (received > maxBytes) throw new UploadRefusal(413, `the file exceeds the upload limit of ${maxBytes} bytes`);
        if (received > held.bytes) {
          if (!budget.take(received - held.bytes)) throw overBudget();
          held.bytes = received;
        }
        yield chunk;
        continue;
      }
      if (req.readableEnded) return;
      if (req.errored || req.destroyed) throw req.errored ?? new Error('the client went away');
      await new Promise((resolve) => {
        const events = ['readable', 'end', 'error', 'close'];
        wake = () => {
          for (const event of events) req.off(event, wake);
          wake = () => {};
          resolve();
        };
        for (const event of events) req.on(event, wake);
      });
    }
  } finally {
    clearInterval(pace);
  }
}
