// The view state in a URL: `?scene=<id>` names a shared scene (streamed from
// /scenes/<id>.dp), the hash carries what is needed to see it again the same way:
//   mode=dp  split=ep (the baseline beside DP, absent when not split)  up=z  ds=1
//   cam=px,py,pz,tx,ty,tz (camera position and orbit target, world units)
//   lights=d,x,y,z,dr,dg,db,sr,sg,sb;p,… (d: directional, xyz towards the light; p: point;
//     then the light's diffuse and specular colour, 0..1). A light whose two colours are
//     equal is written with one, d,x,y,z,r,g,b — the form of links made before lights
//     had two colours, which are still read (that colour for both).
//   shin=40  amb=0.06  kd=r,g,b  ks=r,g,b (material override, 0..1)
//   budget=500000 (the most DPs a version-2 scene draws, absent for no budget)
export const HASH_KEYS = ['mode', 'split', 'up', 'ds', 'cam', 'lights', 'shin', 'amb', 'kd', 'ks', 'budget'];

const num = (x) => {
  if (!Number.isFinite(x)) return '0';
  const s = Number(x.toPrecision(7)).toString();
  return s === '-0' ? '0' : s;
};

function numbers(text, n) {
  if (typeof text !== 'string') return null;
  const v = text.split(',').map(Number);
  return v.length === n && v.every(Number.isFinite) ? v : null;
}

// The renderer works in 32-bit floats and squares camera-space distances: a camera
// coordinate past MAX_CAMERA_COORDINATE overflows there (a blank view), and a position
// within float rounding of its target has no view direction.
export const MAX_CAMERA_COORDINATE = 1e18;

/** [px, py, pz, tx, ty, tz] → whether the renderer can look from p at t. */
export function usableCamera(v) {
  if (!v.every((x) => Math.abs(x) <= MAX_CAMERA_COORDINATE)) return false;
  const distance = Math.hypot(v[0] - v[3], v[1] - v[4], v[2] - v[5]);
  return distance > 1e-6 * Math.max(...v.map(Math.abs)) && distance > 0;
}

/** state → 'mode=dp&cam=…' (no leading '#'). */
export function encodeHash(state) {
  const p = new URLSearchParams();
  if (state.mode) p.set('mode', state.mode);
  if (state.split && state.baseline) p.set('split', state.baseline);
  if (state.up) p.set('up', state.up);
  if (state.doubleSided !== undefined) p.set('ds', state.doubleSided ? '1' : '0');
  if (state.camera) p.set('cam', [...state.camera.position, ...state.camera.target].map(num).join(','));
  if (state.lights?.length) {
    p.set('lights', state.lights.map((l) => {
      const d = (l.diffuse ?? l.color).map(num), s = (l.specular ?? l.color).map(num);
      const colours = d.every((x, i) => x === s[i]) ? d : [...d, ...s];
      return [l.type === 'point' ? 'p' : 'd', ...l.position.map(num), ...colours].join(',');
    }).join(';'));
  }
  if (state.shininess !== undefined) p.set('shin', num(state.shininess));
  if (state.ambient !== undefined) p.set('amb', num(state.ambient));
  if (state.material?.override) {
    p.set('kd', state.material.diffuse.map(num).join(','));
    p.set('ks', state.material.specular.map(num).join(','));
  }
  if (Number.isFinite(state.budget) && state.budget > 0) p.set('budget', String(Math.round(state.budget)));
  return p.toString().replace(/%2C/g, ',').replace(/%3B/g, ';');
}

/**
 * '#mode=…' or 'mode=…' → a partial state with only the fields given and valid; unknown
 * or malformed fields are left out (and named in `ignored`).
 */
export function decodeHash(hash, { modes = null, baselines = null } = {}) {
  const p = new URLSearchParams(String(hash ?? '').replace(/^#/, ''));
  const out = {}, ignored = [];
  const bad = (k) => ignored.push(k);
  if (p.has('mode')) {
    const m = p.get('mode');
    if (!modes || modes.includes(m)) out.mode = m; else bad('mode');
  }
  if (p.has('split')) {
    const b = p.get('split');
    if (!baselines || baselines.includes(b)) { out.split = true; out.baseline = b; } else bad('split');
  }
  if (p.has('up')) {
    const u = p.get('up');
    if (u === 'y' || u === 'z') out.up = u; else bad('up');
  }
  if (p.has('ds')) out.doubleSided = p.get('ds') === '1';
  if (p.has('cam')) {
    const v = numbers(p.get('cam'), 6);
    if (v && usableCamera(v)) out.camera = { position: v.slice(0, 3), target: v.slice(3) };
    else bad('cam');
  }
  if (p.has('lights')) {
    const lights = [];
    for (const part of p.get('lights').split(';').slice(0, 4)) {
      const f = part.split(',');
      const v = numbers(f.slice(1).join(','), f.length === 10 ? 9 : 6); // two colours, or one (older links)
      if ((f[0] !== 'd' && f[0] !== 'p') || !v) { lights.length = 0; break; }
      const diffuse = v.slice(3, 6), specular = v.length === 9 ? v.slice(6, 9) : [...diffuse];
      lights.push({ type: f[0] === 'p' ? 'point' : 'directional', position: v.slice(0, 3), diffuse, specular });
    }
    if (lights.length) out.lights = lights; else bad('lights');
  }
  if (p.has('shin')) {
    const s = Number(p.get('shin'));
    if (s > 0 && s <= 10000) out.shininess = s; else bad('shin');
  }
  if (p.has('amb')) {
    const a = Number(p.get('amb'));
    if (a >= 0 && a <= 1) out.ambient = a; else bad('amb');
  }
  if (p.has('kd') || p.has('ks')) {
    const kd = numbers(p.get('kd'), 3), ks = numbers(p.get('ks'), 3);
    if (kd && ks) out.material = { override: true, diffuse: kd, specular: ks }; else bad('kd/ks');
  }
  if (p.has('budget')) {
    const b = Number(p.get('budget'));
    if (Number.isInteger(b) && b > 0) out.budget = b; else bad('budget');
  }
  return { state: out, ignored };
}

/** The shared scene's id from `?scene=<id>` (letters, digits, - and _), or null. */
export function sceneIdFrom(search) {
  const id = new URLSearchParams(search).get('scene');
  if (id === null) return null;
  return /^[A-Za-z0-9_-]{1,128}$/.test(id) ? id : '';
}

export function sceneUrl(id) {
  return `/scenes/${encodeURIComponent(id)}.dp`;
}
