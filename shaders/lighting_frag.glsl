// Diffuse max(0, n·l) + specular max(0, n·h)^shininess summed over the lights, plus an
// ambient term; n, l, h in one frame (l and h need not be normalised). Each light has a
// diffuse and a specular colour (lightDiffuse[i], lightSpecular[i]) that weight the
// surface's kd and ks. Every mode uses this, so the images differ only by their normals
// and coverage. Model pixels are never pure black (each channel >= 2/255), so the
// background identifies holes.
uniform vec3 lightDiffuse[NUM_LIGHTS];
uniform vec3 lightSpecular[NUM_LIGHTS];
uniform vec3 ambient;
uniform float shininess;

vec3 shadeLight(vec3 n, vec3 l, vec3 h, vec3 kd, vec3 ks, vec3 diffuseColor, vec3 specularColor) {
  float diff = max(0.0, dot(n, normalize(l)));
  float spec = pow(max(0.0, dot(n, normalize(h))), shininess);
  // = diffuseColor kd diff + specularColor ks spec, written so that a light whose two
  // colours are equal gives, bit for bit, the colour·(kd diff + ks spec) of one colour
  vec3 sk = ks * spec;
  return diffuseColor * (kd * diff + sk) + (specularColor - diffuseColor) * sk;
}

vec4 finishColor(vec3 c) {
  return vec4(clamp(c, vec3(2.0 / 255.0), vec3(1.0)), 1.0);
}
