// Light and half vectors of a DP at tangent-plane offset (s1, s2), SPEC §3 / paper
// eq. 12–14, in the DP's local frame (ex = u, ey = v, ez = n):
//   l_p = l − (s1 ex + s2 ey)/|A−x|                      (the units-correct light vector)
//   h_p = (l + w) + s1 dH/ds1 + s2 dH/ds2,
//   dH/ds1 = ((l·ex) l − ex)/|A−x| + ((w·ex) w − ex)/|B−x|  (ds2: the same with ey)
// with l, w the unit light and eye directions at x. H(0,0) is the un-normalised l + w whose
// derivative eq. 13 takes (its direction is h). Directional lights (lightPos.w = 0) drop
// the 1/|A−x| terms. Grouped: s1 dH/ds1 + s2 dH/ds2 = ((l·s) l − s)/|A−x| + ((w·s) w − s)/|B−x|
// with s = (s1, s2, 0).
uniform vec4 lightPos[NUM_LIGHTS];
uniform vec3 cameraPosition;

void dpLightVectors(vec3 x, vec3 u, vec3 v, vec3 n, float s1, float s2, out vec3 Lloc[NUM_LIGHTS], out vec3 Hloc[NUM_LIGHTS]) {
  vec3 E = cameraPosition - x;
  float invDe = inversesqrt(dot(E, E));
  vec3 w = vec3(dot(E, u), dot(E, v), dot(E, n)) * invDe;
  vec3 s = vec3(s1, s2, 0.0);
  vec3 hw = w + (dot(w.xy, s.xy) * w - s) * invDe;
  for (int i = 0; i < NUM_LIGHTS; i++) {
    vec3 Lw = lightPos[i].xyz - lightPos[i].w * x; // point: A − x; directional: the direction
    float invDl = inversesqrt(dot(Lw, Lw));
    vec3 l = vec3(dot(Lw, u), dot(Lw, v), dot(Lw, n)) * invDl;
    invDl *= lightPos[i].w;
    Lloc[i] = l - s * invDl;
    Hloc[i] = l + hw + (dot(l.xy, s.xy) * l - s) * invDl;
  }
}

#ifdef DP_FRAGMENT_STAGE
// The same, shaded at once for the deferred pass, unrolled by hand (no arrays indexed in
// loops: SwiftShader keeps those in memory). nrm is the DP's local normal at (s1, s2).
vec3 dpShadeOne(vec4 lp, vec3 cd, vec3 cs, vec3 x, vec3 u, vec3 v, vec3 n, vec3 s, vec3 hw, vec3 nrm, vec3 kd, vec3 ks) {
  vec3 Lw = lp.xyz - lp.w * x;
  float invDl = inversesqrt(dot(Lw, Lw));
  vec3 l = vec3(dot(Lw, u), dot(Lw, v), dot(Lw, n)) * invDl;
  invDl *= lp.w;
  return shadeLight(nrm, l - s * invDl, l + hw + (dot(l.xy, s.xy) * l - s) * invDl, kd, ks, cd, cs);
}

vec3 dpShade(vec3 x, vec3 u, vec3 v, vec3 n, float s1, float s2, vec3 nrm, vec3 kd, vec3 ks) {
  vec3 E = cameraPosition - x;
  float invDe = inversesqrt(dot(E, E));
  vec3 w = vec3(dot(E, u), dot(E, v), dot(E, n)) * invDe;
  vec3 s = vec3(s1, s2, 0.0);
  vec3 hw = w + (dot(w.xy, s.xy) * w - s) * invDe;
  vec3 c = ambient * kd;
  c += dpShadeOne(lightPos[0], lightDiffuse[0], lightSpecular[0], x, u, v, n, s, hw, nrm, kd, ks);
#if NUM_LIGHTS > 1
  c += dpShadeOne(lightPos[1], lightDiffuse[1], lightSpecular[1], x, u, v, n, s, hw, nrm, kd, ks);
#endif
#if NUM_LIGHTS > 2
  c += dpShadeOne(lightPos[2], lightDiffuse[2], lightSpecular[2], x, u, v, n, s, hw, nrm, kd, ks);
#endif
#if NUM_LIGHTS > 3
  c += dpShadeOne(lightPos[3], lightDiffuse[3], lightSpecular[3], x, u, v, n, s, hw, nrm, kd, ks);
#endif
  return c;
}
#endif
