// POST /api/scenes: the body is a `.dp` file, either version. It is validated whole (a
// version-2 file with every node present) by the same decoder the browser uses, while it streams to the store, so an invalid or oversized file is
// refused without ever becoming a scene, and what an upload holds in memory is bounded
// by the upload budget (server/upload_body.js).
import { DPFileDecoder } from '../format/dp_file_decoder.js';
import { DPFormatError } from '../format/dp_format_error.js';
import { closeLingering } from './lingering_close.js';
import { sendJson } from './respond.js';
import { StoreFullError } from './scene_store.js';
import { UploadRefusal, overBudget, uploadBody } from './upload_body.js';

export const DEFAULT_MAX_UPLOAD_BYTES = 64 << 20;

// The bytes of the body, checked as they pass; throws before the last one is yielded if
// the file is invalid, so the store never commits it.
async function* validated(chunks, decoder) {
  for await (const chunk of chunks) {
    decoder.feed(chunk);
    yield chunk;
  }
  decoder.endWhole();
}

// A refusal, maybe mid-body: answered, then the connection closes lingering
// (server/lingering_close.js) so that a client still sending its body reads the answer.
export function refuse(req, res, status, error, headers = {}, maxDrainBytes = DEFAULT_MAX_UPLOAD_BYTES) {
  closeLingering(req, maxDrainBytes);
  sendJson(res, status, { error }, { ...headers, Connection: 'close' });
}

/** limits: { maxBytes, budget, timeoutMs, minBytesPerSecond, windowMs } (server/upload_body.js) */
export async function uploadScene(req, res, store, limits) {
  const { maxBytes, budget } = limits;
  const no = (status, error, headers) => refuse(req, res, status, error, headers, maxBytes);
  const encoding = req.headers['content-encoding'];
  if (encoding && encoding !== 'identity') return no(415, `unsupported Content-Encoding '${encoding}'`);
  const declared = req.headers['content-length'] === undefined ? undefined : Number(req.headers['content-length']);
  if (declared > maxBytes) return no(413, `the file exceeds the upload limit of ${maxBytes} bytes`);
  const held = { bytes: declared ?? 0 };
  if (!budget.take(held.bytes)) {
    const { status, message, headers } = overBudget();
    return no(status, message, headers);
  }
  const decoder = new DPFileDecoder({ totalBytes: declared });
  let stored;
  try {
    stored = await store.put(validated(uploadBody(req, limits, held), decoder));
  } catch (e) {
    if (req.destroyed && !req.complete) return; // the client went away: nobody to answer
    if (e instanceof DPFormatError) return no(400, e.message);
    if (e instanceof UploadRefusal) return no(e.status, e.message, e.headers);
    if (e instanceof StoreFullError) return no(507, e.message);
    throw e;
  } finally {
    budget.give(held.bytes);
  }
  const scene = `/scenes/${stored.id}.dp`;
  sendJson(res, stored.created ? 201 : 200, { id: stored.id, url: `/?scene=${stored.id}`, scene }, { Location: scene });
}
