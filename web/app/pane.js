// One pane of the view: a WebGL2 canvas with its own three.js renderer, a label (the
// mode, in a split screen) and a note (what the pane waits for, or why it is empty), and
// the drawable it shows (drawables.js) with the key it was made for.
import * as THREE from 'three';

export class Pane {
  /** @param {string} name 'main' or 'baseline'; onContextLost(): the GPU reset or ran out of memory */
  constructor(name, onContextLost) {
    this.name = name;
    this.el = document.createElement('div');
    this.el.className = `pane pane-${name}`;
    this.canvas = document.createElement('canvas');
    this.label = document.createElement('div');
    this.label.className = 'pane-label';
    this.note = document.createElement('div');
    this.note.className = 'pane-note';
    this.el.append(this.canvas, this.label, this.note);
    const gl = this.canvas.getContext('webgl2', {
      antialias: false, preserveDrawingBuffer: true, alpha: false, depth: true, stencil: false,
      powerPreference: 'high-performance',
    });
    if (!gl) throw new Error('WebGL2 is not available in this browser (or it is turned off): the scene cannot be drawn');
    this.gl = gl;
    this.renderer = new THREE.WebGLRenderer({ canvas: this.canvas, context: gl, antialias: false, preserveDrawingBuffer: true });
    this.renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
    this.renderer.setPixelRatio(1);
    this.canvas.addEventListener('webglcontextlost', (e) => {
      e.preventDefault();
      onContextLost();
    });
    this.key = null;
    this.drawable = null;
    this.building = null;
    this.width = 1;
    this.height = 1;
  }

  setSize(w, h) {
    w = Math.max(1, Math.floor(w));
    h = Math.max(1, Math.floor(h));
    if (w === this.width && h === this.height) return false;
    this.width = w;
    this.height = h;
    this.renderer.setSize(w, h, false);
    return true;
  }

  setNote(text) {
    this.note.textContent = text || '';
    this.note.hidden = !text;
  }

  dispose() {
    this.drawable?.dispose?.();
    this.drawable = null;
    this.key = null;
  }
}
