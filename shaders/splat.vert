// Splat baselines of SPEC §7 from the DP data texture (t0.w holds the bounding-ball radius
// instead of a). Flat shaded: one colour per splat from its normal, with exact light and
// half vectors at its centre. Splats facing away are dropped (or flipped, DOUBLE_SIDED).
//   SPLAT_SP  square parallel to the view plane, half-width = radius · splatScale
//   SPLAT_RP  the bounding rectangle of the tangent disc's orthographic projection onto the
//             plane through x parallel to the view plane: half-sides r (major axis, ⟂ n in
//             the view plane) and r·|n·f| (minor axis)
//   SPLAT_EP  the RP rectangle with the closest of 256 ellipse masks; EP_DEPTH pushes the
//             splat back by depthOffset·r (visibility pass)
precision highp float;
precision highp int;

#include "dp_fetch.glsl"
#include "lighting_frag.glsl"

uniform mat4 viewMatrix;
uniform mat4 projectionMatrix;
uniform vec3 cameraPosition;
uniform vec4 lightPos[NUM_LIGHTS];
uniform float splatScale;
uniform float depthOffset;

flat out vec3 vColor;
out vec2 vMaskTc;
flat out float vMaskLayer;

void main() {
  int i; vec2 c;
  if (!dpVertex(i, c)) { gl_Position = vec4(2.0, 2.0, 2.0, 1.0); return; }
  DP d = fetchDP(i);
  float r = d.a;
  vec3 n = d.n;
  vec3 toEye = cameraPosition - d.x;
  if (dot(n, toEye) < 0.0) {
#ifdef DOUBLE_SIDED
    n = -n;
#else
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    return;
#endif
  }
  vec3 right = vec3(viewMatrix[0][0], viewMatrix[1][0], viewMatrix[2][0]);
  vec3 up = vec3(viewMatrix[0][1], viewMatrix[1][1], viewMatrix[2][1]);
  vec3 fwd = -vec3(viewMatrix[0][2], viewMatrix[1][2], viewMatrix[2][2]);
  vec3 p;
#ifdef SPLAT_SP
  float hw = r * splatScale;
  p = d.x + hw * (c.x * right + c.y * up);
  vMaskTc = vec2(0.0);
  vMaskLayer = 0.0;
#else
  vec3 major = cross(fwd, n);
  float ml = length(major);
  major = ml > 1e-6 ? major / ml : right;
  vec3 minor = cross(fwd, major);
  float q = abs(dot(n, fwd));
  p = d.x + r * splatScale * (c.x * major + q * c.y * minor);
  float layer = clamp(floor(q * 256.0), 0.0, 255.0);
  vMaskLayer = layer;
  vMaskTc = 0.5 + 0.5 * vec2(c.x, c.y * q); // the mask's ellipse has axes 1 and (layer + 0.5)/256 ≈ q
#endif
  vec4 pv = viewMatrix * vec4(p, 1.0);
#ifdef EP_DEPTH
  pv.xyz += normalize(pv.xyz) * depthOffset * r; // away from the eye
#endif
  gl_Position = projectionMatrix * pv;
  // flat shading at the centre
  vec3 w = normalize(toEye);
  vec3 col = ambient * d.kd;
  for (int k = 0; k < NUM_LIGHTS; k++) {
    vec3 l = lightPos[k].w > 0.5 ? normalize(lightPos[k].xyz - d.x) : lightPos[k].xyz;
    col += shadeLight(n, l, l + w, d.kd, d.ks, lightDiffuse[k], lightSpecular[k]);
  }
  vColor = col;
}
