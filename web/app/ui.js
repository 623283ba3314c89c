// The page's status area: messages (errors in red), the message over the view, the
// progress of a build by stage or of a download, with its cancel button; and number and
// file helpers.
const STAGES = [['parse', 'parse'], ['curvature', 'curvature'], ['sizing', 'sizing'], ['simplify', 'simplification'], ['fit', 'fitting'], ['encode', 'encoding']];
const STAGE_ALIASES = { simplification: 'simplify', simplifying: 'simplify', encoding: 'encode', fitting: 'fit' };

export const $ = (id) => document.getElementById(id);
export const fmt = (n) => Number(n).toLocaleString('en-US');
export const fmtBytes = (b) => (b === undefined || b === null ? '?' : b < 1024 ? `${b} B` : b < 1 << 20 ? `${(b / 1024).toFixed(1)} KB` : `${(b / (1 << 20)).toFixed(2)} MB`);

export const errorLog = [];

export function showMessage(text, isError = false) {
  $('message').textContent = text;
  $('message').classList.toggle('error', isError);
  if (isError && errorLog.length < 100) errorLog.push(text);
}

export function showViewportMessage(text, isError = false) {
  const el = $('viewport-message');
  el.textContent = text || '';
  el.hidden = !text;
  el.classList.toggle('error', isError);
}

let cancelAction = null;
export function setBusy(stage, done, total, { stages = false, cancel = null } = {}) {
  $('status').hidden = false;
  $('stage').textContent = total ? `${stage}: ${fmt(done)} / ${fmt(total)}` : stage;
  $('progress').value = total ? done / total : 0;
  if (!total) $('progress').removeAttribute('value');
  cancelAction = cancel;
  $('cancel').hidden = !cancel;
  const list = $('stages');
  list.hidden = !stages;
  if (stages && list.dataset.current !== stages) {
    list.dataset.current = stages;
    // simplify_step_K: a hierarchy's step K, built in tiles
    const key = STAGE_ALIASES[stages] ?? (stages.startsWith('simplify_step_') ? 'simplify' : stages);
    const at = STAGES.findIndex(([k]) => k === key);
    list.replaceChildren(...STAGES.map(([k, label], i) => {
      const li = document.createElement('li');
      li.textContent = label;
      li.dataset.stage = k;
      if (i < at) li.className = 'done';
      else if (i === at) li.className = 'current';
      return li;
    }));
  }
}

export function clearBusy() {
  $('status').hidden = true;
  delete $('stages').dataset.current;
  cancelAction = null;
}

/** Runs the cancel action of what is in progress (the Cancel button). */
export function cancelBusy() {
  cancelAction?.();
}

/** Saves a blob under a name (an <a download>). */
export function download(blob, name) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}
