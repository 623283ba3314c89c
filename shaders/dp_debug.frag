// Debug views of differential points (same vertex stage as dp.vert):
//   DEBUG_WIREFRAME  the rectangles r_p outlined (cf. paper Fig. 4), interiors dimly shaded
//   DEBUG_KU / _KV / _MEAN / _GAUSS / _RHO  false colour (blue < 0 < red, white at 0) of
//   ku, kv, (ku+kv)/2, ku·kv or rho, scaled by falseRange (rho: 1) and lightly shaded.
precision highp float;
precision highp int;
precision highp sampler2DArray;

#include "lighting_frag.glsl"

uniform sampler2DArray normalMaps;
uniform float falseRange;

in vec2 vTc;
in vec2 vCorner;
flat in float vLayer;
flat in float vRho;
flat in vec2 vK;
flat in vec3 vKd;
flat in vec3 vKs;
in vec3 vL[NUM_LIGHTS];
in vec3 vH[NUM_LIGHTS];

layout(location = 0) out vec4 fragColor;

vec3 diverging(float x) {
  x = clamp(x, -1.0, 1.0);
  vec3 blue = vec3(0.23, 0.30, 0.75), white = vec3(0.87), red = vec3(0.71, 0.02, 0.15);
  return x < 0.0 ? mix(white, blue, -x) : mix(white, red, x);
}

void main() {
  vec3 n = texture(normalMaps, vec3(vTc, vLayer)).xyz;
#ifdef NM_UNORM
  n = n * 2.0 - 1.0;
#endif
  n = normalize(n);
#ifdef DOUBLE_SIDED
  if (!gl_FrontFacing) n = -n;
#endif
  float diff = 0.0;
  for (int i = 0; i < NUM_LIGHTS; i++) diff += max(0.0, dot(n, normalize(vL[i]))) * lightDiffuse[i].g;
  float shade = 0.35 + 0.65 * clamp(diff, 0.0, 1.0);
#ifdef DEBUG_WIREFRAME
  vec2 e = (1.0 - abs(vCorner)) / max(fwidth(vCorner), vec2(1e-6)); // pixels to the border
  float edge = 1.0 - clamp(min(e.x, e.y) - 0.5, 0.0, 1.0);
  vec3 c = mix(vKd * shade * 0.8, vec3(0.05, 0.05, 0.3), edge);
#else
  float value;
#if defined(DEBUG_KU)
  value = vK.x / falseRange;
#elif defined(DEBUG_KV)
  value = vK.y / falseRange;
#elif defined(DEBUG_MEAN)
  value = 0.5 * (vK.x + vK.y) / falseRange;
#elif defined(DEBUG_GAUSS)
  value = vK.x * vK.y / falseRange;
#else
  value = vRho;
#endif
  vec3 c = diverging(value) * shade;
#endif
  fragColor = finishColor(c);
}
