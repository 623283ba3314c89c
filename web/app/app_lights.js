// The app's lights ({ type, position, diffuse, specular }: what the panel edits and links
// carry) and the light rig of web/render/lights.js that the drawables take.
import { DEFAULT_AMBIENT, DEFAULT_SHININESS, MAX_LIGHTS, lightColors } from '../render/lights.js';

/**
 * An app light, { type, position, diffuse, specular }, from one given with both colours,
 * one of them, or the single `color` of older states (both colours).
 */
export function appLight(l) {
  return { type: l.type === 'point' ? 'point' : 'directional', position: [...l.position], ...lightColors(l) };
}

/** The light rig of lights.js from the app's lights (a directional light's position is its direction). */
export function rigOf(lights, shininess = DEFAULT_SHININESS, ambient = DEFAULT_AMBIENT[0]) {
  return {
    lights: lights.slice(0, MAX_LIGHTS).map(appLight).map((l) => (l.type === 'point'
      ? { type: 'point', position: l.position, diffuse: l.diffuse, specular: l.specular }
      : { type: 'directional', direction: l.position, diffuse: l.diffuse, specular: l.specular })),
    ambient: [ambient, ambient, ambient],
    shininess,
  };
}
