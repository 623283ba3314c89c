// Reference: per-pixel Phong (the shading of lighting_frag.glsl) with the interpolated,
// renormalised vertex normals and exact per-pixel light and half vectors.
precision highp float;
#include "lighting_frag.glsl"
uniform vec4 lightPos[NUM_LIGHTS];
uniform vec3 cameraPosition;
uniform vec3 kd;
uniform vec3 ks;
in vec3 vWorld;
in vec3 vNormal;
layout(location = 0) out vec4 fragColor;
void main() {
  vec3 n = normalize(vNormal);
#ifdef DOUBLE_SIDED
  if (!gl_FrontFacing) n = -n;
#endif
  vec3 w = normalize(cameraPosition - vWorld);
  vec3 c = ambient * kd;
  for (int i = 0; i < NUM_LIGHTS; i++) {
    vec3 l = lightPos[i].w > 0.5 ? normalize(lightPos[i].xyz - vWorld) : lightPos[i].xyz;
    c += shadeLight(n, l, l + w, kd, ks, lightDiffuse[i], lightSpecular[i]);
  }
  fragColor = finishColor(c);
}
