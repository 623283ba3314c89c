// Lights: point lights (a position) and directional lights (a direction towards the
// light), each with a diffuse and a specular colour; up to MAX_LIGHTS, packed into the
// uniforms every material shares. The default rig is placed relative to the camera, so
// every view is lit alike: a white directional key light from the upper left and a dimmer
// point light at the upper right, one bounding radius beyond the camera's side; each has
// the same diffuse and specular colour.
import * as THREE from 'three';

export const MAX_LIGHTS = 4;
export const DEFAULT_SHININESS = 40;
export const DEFAULT_AMBIENT = [0.06, 0.06, 0.06];

/**
 * @param {THREE.Camera} camera  after makeCamera (userData.center, userData.radius)
 * @returns {{ lights: {type:'point'|'directional', position?, direction?, diffuse, specular}[], ambient, shininess }}
 */
export function defaultLights(camera) {
  const right = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 0);
  const up = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 1);
  const back = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 2);
  const r = camera.userData.radius ?? 1;
  const key = new THREE.Vector3().addScaledVector(right, -0.45).addScaledVector(up, 0.6).addScaledVector(back, 0.75).normalize();
  const fill = camera.position.clone().addScaledVector(right, 2.5 * r).addScaledVector(up, 1.5 * r);
  return {
    lights: [
      { type: 'directional', direction: key.toArray(), diffuse: [0.75, 0.75, 0.75], specular: [0.75, 0.75, 0.75] },
      { type: 'point', position: fill.toArray(), diffuse: [0.35, 0.35, 0.35], specular: [0.35, 0.35, 0.35] },
    ],
    ambient: DEFAULT_AMBIENT,
    shininess: DEFAULT_SHININESS,
  };
}

/**
 * A light's two colours: { diffuse, specular } from its own fields, a missing one from the
 * other, and a light with only the single `color` of earlier rigs (old share links) gets it
 * for both.
 */
export function lightColors(l) {
  const d = l.diffuse ?? l.color ?? l.specular, s = l.specular ?? l.color ?? l.diffuse;
  if (!d || !s) throw new Error('a light needs a diffuse and a specular colour (or one colour)');
  return { diffuse: [...d], specular: [...s] };
}

/**
 * The shared uniforms: lightPos[i] = (xyz, 1) point / (direction, 0), lightDiffuse[i],
 * lightSpecular[i] (lighting_frag.glsl).
 */
export function lightUniforms(rig) {
  if (rig.lights.length < 1 || rig.lights.length > MAX_LIGHTS) {
    throw new Error(`between 1 and ${MAX_LIGHTS} lights, got ${rig.lights.length}`);
  }
  const pos = [], dif = [], spe = [];
  for (const l of rig.lights) {
    if (l.type === 'point') pos.push(new THREE.Vector4(...l.position, 1));
    else {
      const d = new THREE.Vector3(...l.direction).normalize();
      pos.push(new THREE.Vector4(d.x, d.y, d.z, 0));
    }
    const c = lightColors(l);
    dif.push(new THREE.Vector3(...c.diffuse));
    spe.push(new THREE.Vector3(...c.specular));
  }
  return {
    lightPos: { value: pos },
    lightDiffuse: { value: dif },
    lightSpecular: { value: spe },
    ambient: { value: new THREE.Vector3(...rig.ambient) },
    shininess: { value: rig.shininess },
  };
}
