// Redraw on demand, one frame in flight: a request marks the view dirty and asks for an
// animation frame; the frame prepares what the panes need (which may take a while: shaders,
// splat radii), draws, and the next frame starts only once the GPU has finished this one
// (a fence), so slow frames (software GL) never queue up and the page stays responsive.
export class FrameLoop {
  /**
   * hooks: canDraw() → false stops everything (a failed viewer); prepare() → Promise, what
   * the frame needs; draw() → the fences [{ gl, sync }] of what it drew; finished() once
   * the GPU has; idle() when a frame was asked for and nothing had changed.
   */
  constructor(hooks) {
    this.hooks = hooks;
    this.dirty = false;
    this.scheduled = false;
    this.preparing = false;
    this.inFlight = false;
    this.t0 = 0;
    this.ms = null; // the last frame, from its first draw call to its fence
    this.draws = 0;
  }

  /** Nothing waiting to be drawn, nothing being prepared, the last frame finished. */
  get quiet() {
    return !this.dirty && !this.scheduled && !this.preparing && !this.inFlight;
  }

  request() {
    this.dirty = true;
    this._schedule();
  }

  _schedule() {
    if (!this.hooks.canDraw() || this.scheduled || this.inFlight || this.preparing) return;
    this.scheduled = true;
    requestAnimationFrame(() => this._tick());
  }

  async _tick() {
    this.scheduled = false;
    if (!this.dirty) return this.hooks.idle();
    await this.drawNow();
  }

  /** Prepares and draws now (not waiting for an animation frame). */
  async drawNow() {
    if (!this.hooks.canDraw()) return;
    this.dirty = false;
    this.preparing = true;
    try {
      await this.hooks.prepare();
    } finally {
      this.preparing = false;
    }
    if (!this.hooks.canDraw()) return;
    this.t0 = performance.now();
    const fences = this.hooks.draw();
    this.draws++;
    this.inFlight = true;
    const finish = () => {
      this.inFlight = false;
      this.ms = performance.now() - this.t0;
      this.hooks.finished();
      if (this.dirty) this._schedule();
      else this.hooks.idle();
    };
    if (!fences.length) return finish();
    const poll = () => {
      const done = fences.every(({ gl, sync }) => gl.getSyncParameter(sync, gl.SYNC_STATUS) === gl.SIGNALED || gl.isContextLost());
      if (!done) return void setTimeout(poll, 2);
      for (const { gl, sync } of fences) gl.deleteSync(sync);
      finish();
    };
    setTimeout(poll, 0);
  }
}
