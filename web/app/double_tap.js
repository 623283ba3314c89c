// A double tap (two short touches close in time and place; touch sends no dblclick) or a
// double click on an element.

// a tap: shorter and smaller than this; a double tap: two taps this close in time
const DOUBLE_TAP = { ms: 350, px: 12 };

/** Calls onDoubleTap() for each double tap or double click on el. */
export function listenForDoubleTap(el, onDoubleTap) {
  let down = null, lastTap = null;
  el.addEventListener('pointerdown', (e) => {
    if (!e.isPrimary) {
      // a second finger: a pinch or a pan, not a tap
      if (down) down.multi = true;
      lastTap = null;
    } else down = e.pointerType === 'touch' ? { x: e.clientX, y: e.clientY, t: e.timeStamp, id: e.pointerId, multi: false } : null;
  });
  el.addEventListener('pointerup', (e) => {
    const d = down;
    if (!d || e.pointerId !== d.id) return;
    down = null;
    const tap = !d.multi && e.timeStamp - d.t < DOUBLE_TAP.ms && Math.hypot(e.clientX - d.x, e.clientY - d.y) < DOUBLE_TAP.px;
    if (!tap) { lastTap = null; return; }
    if (lastTap && e.timeStamp - lastTap.t < DOUBLE_TAP.ms && Math.hypot(e.clientX - lastTap.x, e.clientY - lastTap.y) < 2 * DOUBLE_TAP.px) {
      lastTap = null;
      onDoubleTap();
    } else lastTap = { x: e.clientX, y: e.clientY, t: e.timeStamp };
  });
  el.addEventListener('dblclick', () => onDoubleTap());
}
