// The colours baked for the peers (web/render/sample_shading.js): shaders/splat.vert's flat
// shading at the sample, worked out by hand for a light along the normal, a grazing one and
// a sample facing away.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { shadeSamples } from '../../web/render/sample_shading.js';

const sample = (n, kd = [200, 100, 50], ks = [255, 255, 255]) => ({
  count: 1, position: new Float32Array([0, 0, 0]), n: new Float32Array(n),
  diffuse: Uint8Array.from(kd), specular: Uint8Array.from(ks),
});
const rig = (lights, shininess = 40) => ({ lights, ambient: [0.1, 0.1, 0.1], shininess });
const close = (a, b, msg) => a.forEach((x, i) => assert.ok(Math.abs(x - b[i]) < 1e-6, `${msg}: ${[...a]} vs ${b}`));

test('a light and the eye along the normal: ambient + diffuse·(kd + ks), clamped to 1', () => {
  const white = { type: 'directional', direction: [0, 0, 2], diffuse: [0.3, 0.3, 0.3], specular: [0.3, 0.3, 0.3] };
  const { rgb, visible } = shadeSamples(sample([0, 0, 1], [200, 100, 50], [20, 10, 0]), rig([white]), [0, 0, 5]);
  assert.equal(visible[0], 1);
  close(rgb, [0.1 * 200 / 255 + 0.3 * (200 + 20) / 255, 0.1 * 100 / 255 + 0.3 * (100 + 10) / 255, 0.1 * 50 / 255 + 0.3 * 50 / 255], 'rgb');
  const bright = shadeSamples(sample([0, 0, 1]), rig([{ ...white, diffuse: [1, 1, 1], specular: [1, 1, 1] }]), [0, 0, 5]);
  close(bright.rgb, [1, 1, 1], 'clamped');
});

test('a point light at 60° from the normal, the eye along it: cos 60° diffuse, (cos 30°)^s specular', () => {
  const l = { type: 'point', position: [Math.sin(Math.PI / 3) * 4, 0, Math.cos(Math.PI / 3) * 4], diffuse: [0.5, 0.5, 0.5], specular: [0.2, 0.2, 0.2] };
  const { rgb } = shadeSamples(sample([0, 0, 1], [255, 0, 0], [0, 255, 0]), rig([l], 8), [0, 0, 3]);
  const spec = Math.cos(Math.PI / 6) ** 8;
  close(rgb, [0.1 + 0.5 * 0.5, 0.2 * spec, 2 / 255], 'rgb');
});

test('a sample facing away is hidden, or shaded as its flipped self when double-sided', () => {
  const l = { type: 'directional', direction: [0, 0, -1], diffuse: [0.5, 0.5, 0.5], specular: [0.5, 0.5, 0.5] };
  const away = sample([0, 0, 1]);
  assert.equal(shadeSamples(away, rig([l]), [0, 0, -5]).visible[0], 0);
  const two = shadeSamples(away, rig([l]), [0, 0, -5], { doubleSided: true });
  assert.equal(two.visible[0], 1);
  close(two.rgb, shadeSamples(sample([0, 0, -1]), rig([l]), [0, 0, -5]).rgb, 'flipped');
});
