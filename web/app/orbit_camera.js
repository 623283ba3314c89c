// The one camera every pane shares, orbited with three's OrbitControls about a target:
// its up axis, its state (for links), the default view of render_page.js, re-framing the
// model, and the clip planes that hold the model's bounding sphere.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { makeCamera, DEFAULT_VIEW, DEFAULT_FOV } from '../render/view.js';

/** Near and far planes of `camera` that hold the sphere (center, radius), if there is one. */
export function clipPlanes(camera, sphere) {
  if (sphere) {
    const dc = camera.position.distanceTo(new THREE.Vector3(...sphere.center));
    camera.near = Math.max(dc - 1.5 * sphere.radius, 1e-3 * dc, 1e-6 * sphere.radius);
    camera.far = dc + 1.5 * sphere.radius;
    camera.updateProjectionMatrix();
  }
  camera.updateMatrixWorld();
}

export class OrbitCamera {
  /** element: what the controls listen on; onChange() after every move, onEnd() when a drag ends */
  constructor(element, { onChange, onEnd }) {
    this.element = element;
    this.onChange = onChange;
    this.onEnd = onEnd;
    this.camera = new THREE.PerspectiveCamera(DEFAULT_FOV, 1, 0.01, 100);
    this.up = 'y';
    this.controls = null;
    this._makeControls();
  }

  _makeControls() {
    this.controls?.dispose();
    this.camera.up.set(0, this.up === 'z' ? 0 : 1, this.up === 'z' ? 1 : 0);
    const target = this.controls ? this.controls.target.clone() : new THREE.Vector3();
    this.controls = new OrbitControls(this.camera, this.element);
    this.controls.target.copy(target);
    this.controls.enableDamping = false;
    this.controls.zoomSpeed = 1.2;
    this.controls.addEventListener('change', () => this.onChange());
    this.controls.addEventListener('end', () => this.onEnd());
  }

  /** 'y' or 'z' up; the controls are made anew about the same target. */
  setUp(up) {
    this.up = up;
    this._makeControls();
  }

  setAspect(aspect) {
    this.camera.aspect = aspect;
    this.camera.updateProjectionMatrix();
  }

  getState() {
    return { position: this.camera.position.toArray(), target: this.controls.target.toArray() };
  }

  setState({ position, target }) {
    this.camera.position.fromArray(position);
    this._lookAt(new THREE.Vector3().fromArray(target));
  }

  /** Camera distance, in bounding-sphere radii, at which the sphere fits the pane's height and width. */
  fitDistance() {
    const half = (DEFAULT_FOV / 2) * Math.PI / 180;
    const hHalf = Math.atan(Math.tan(half) * Math.min(1, this.camera.aspect));
    return 1 / Math.sin(Math.min(half, hHalf));
  }

  /** The default view of render_page.js (view.js) of the box: az 30, el 20, the bounding sphere fitting the pane. */
  reset(bboxMin, bboxMax, view = null) {
    view ??= { ...DEFAULT_VIEW, dist: this.fitDistance() };
    const cam = makeCamera(bboxMin, bboxMax, view, this.camera.aspect, this.up);
    this.camera.position.copy(cam.position);
    this._lookAt(new THREE.Vector3().fromArray(cam.userData.center));
  }

  /** The target back at the sphere's centre and the sphere fitting the pane, seen from where the camera looks now. */
  frame(center, radius) {
    const c = new THREE.Vector3(...center);
    const dir = this.camera.position.clone().sub(this.controls.target);
    if (dir.lengthSq() === 0) dir.set(0, 0, 1);
    dir.setLength(this.fitDistance() * radius);
    this.camera.position.copy(c).add(dir);
    this._lookAt(c);
  }

  _lookAt(target) {
    this.controls.target.copy(target);
    this.camera.lookAt(this.controls.target);
    this.controls.update();
  }
}
