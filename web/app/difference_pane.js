// The difference pane: the per-pixel error of the main pane's mode against the reference
// mesh, as a heat map (image_error.js: RMS over RGB, 0 black to 32 of 255 and more pale
// yellow) with the PSNR over the union of the silhouettes, as `diffpoints compare`
// measures it. Recomputed once the view has settled (150 ms without a frame).
import { pixelError, heatColor } from '../render/image_error.js';
import { BACKGROUND } from './background.js';
import { modeLabel } from './mode_labels.js';

const SETTLE_MS = 150;

export class DifferencePane {
  /**
   * source: { mode(), scene(), viewKey() (what else the picture depends on: camera,
   * lights, …), render(width, height, modes) → Promise<{ canvas }> (the modes side by side) }
   */
  constructor(container, source) {
    this.source = source;
    this.el = document.createElement('div');
    this.el.className = 'pane pane-difference';
    this.canvas = document.createElement('canvas');
    this.label = document.createElement('div');
    this.label.className = 'pane-label';
    this.note = document.createElement('div');
    this.note.className = 'pane-note';
    this.note.hidden = true;
    this.el.append(this.canvas, this.label, this.note);
    container.append(this.el);
    Object.assign(this, { size: [1, 1], key: null, busy: false, pending: false, again: false, timer: null, last: null, removed: false });
  }

  get working() {
    return this.pending || this.busy;
  }

  remove() {
    clearTimeout(this.timer);
    this.removed = true;
    this.el.remove();
  }

  /** Recomputes the map once the view has settled (after the one being computed, if any). */
  schedule() {
    clearTimeout(this.timer);
    this.pending = true;
    this.timer = setTimeout(() => {
      if (this.busy) return void (this.again = true);
      this._update().finally(() => {
        this.pending = false;
        if (this.again) {
          this.again = false;
          this.schedule();
        }
      });
    }, SETTLE_MS);
  }

  _show(note, label = '') {
    this.note.textContent = note;
    this.note.hidden = !note;
    this.label.textContent = label;
  }

  async _update() {
    if (this.removed) return;
    const sc = this.source.scene(), mode = this.source.mode();
    const [w, h] = this.size;
    const key = `${mode}|${this.source.viewKey()}|${sc?.id}|${sc?.meshId}|${sc?.complete}|${w}x${h}`;
    if (key === this.key) return;
    if (!sc?.complete) return this._show('difference: waits for the whole scene…');
    if (!sc.reference) return this._show('difference: this scene came without its source model — open the model file to compare with it');
    this.busy = true;
    try {
      const { canvas } = await this.source.render(w, h, [mode, 'reference']);
      if (this.removed) return;
      const px = canvas.getContext('2d').getImageData(0, 0, 2 * w, h);
      const half = (k) => {
        const data = new Uint8ClampedArray(4 * w * h);
        for (let y = 0; y < h; y++) data.set(px.data.subarray(4 * (y * 2 * w + k * w), 4 * (y * 2 * w + k * w + w)), 4 * y * w);
        return { width: w, height: h, data };
      };
      const r = pixelError(half(0), half(1), BACKGROUND);
      const heat = new ImageData(w, h);
      for (let p = 0; p < w * h; p++) {
        const c = Number.isNaN(r.error[p]) ? BACKGROUND : heatColor(r.error[p]);
        heat.data.set([c[0], c[1], c[2], 255], 4 * p);
      }
      this.canvas.width = w;
      this.canvas.height = h;
      this.canvas.getContext('2d').putImageData(heat, 0, 0);
      this.key = key;
      this.last = { mode, psnr: r.psnr, mse: r.mse, union: r.union, width: w, height: h };
      this._show('', `|${modeLabel(mode)} − reference|: PSNR ${Number.isFinite(r.psnr) ? `${r.psnr.toFixed(2)} dB` : '∞ (identical)'}`);
    } catch (e) {
      this._show(`difference: ${e.message}`);
    } finally {
      this.busy = false;
    }
  }
}
