// The way from a point toward a light, as the lighting's shadow rays and the meshes' light maps
// (shaders/mesh_light_map.comp.glsl) take it.
#ifndef HYBRID_LIGHTS_GLSL
#define HYBRID_LIGHTS_GLSL

struct LightRay {
  vec3 dir;    // unit, toward the light
  float dist;  // to the light (a directional light's: the march's reach)
  float k;     // the soft shadow's sharpness: shadow.softness, capped by the light's size
};
LightRay lightRay(GpuLight light, vec3 p) {
  LightRay r;
  r.k = frame.shadow.y;
  if (light.positionOrDirection.w == LIGHT_DIRECTIONAL) {
    r.dir = -light.positionOrDirection.xyz;
    r.dist = frame.march.z;
    r.k = min(r.k, 1.0 / max(tan(light.colorRadius.w), 1e-4));  // the sun's angular size sets the penumbra
  } else {
    vec3 toLight = light.positionOrDirection.xyz - p;
    r.dist = length(toLight);
    r.dir = toLight / r.dist;
    r.k = min(r.k, r.dist / max(light.colorRadius.w, 1e-4));  // penumbra of a sphere light of that radius
  }
  return r;
}

#endif
