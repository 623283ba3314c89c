// Differential points, per-pixel shading (paper §V): the local normal from the normal map
// of the DP's rho layer at (ku s1, ku s2) (Lemma 1), or with DP_EXACT from eq. 11 itself;
// light and half vectors interpolated from the corners (local frame), normalised here.
precision highp float;
precision highp int;
precision highp sampler2DArray;

#include "lighting_frag.glsl"
#include "dp_normal.glsl"

uniform sampler2DArray normalMaps;

in vec2 vTc;
in vec2 vQ;
flat in float vLayer;
flat in float vRho;
flat in vec3 vKd;
flat in vec3 vKs;
in vec3 vL[NUM_LIGHTS];
in vec3 vH[NUM_LIGHTS];

layout(location = 0) out vec4 fragColor;

void main() {
#ifdef DP_EXACT
  vec3 n = normalize(exactNormal(vQ, vRho));
#else
  vec3 n = normalize(decodeMapNormal(texture(normalMaps, vec3(vTc, vLayer)).xyz));
#endif
#ifdef DOUBLE_SIDED
  if (!gl_FrontFacing) n = -n;
#endif
  vec3 c = ambient * vKd;
  for (int i = 0; i < NUM_LIGHTS; i++) c += shadeLight(n, vL[i], vH[i], vKd, vKs, lightDiffuse[i], lightSpecular[i]);
  fragColor = finishColor(c);
}
