// The glTF metallic-roughness model (GGX / Smith / Schlick), so SDF and mesh surfaces match, and
// the dissertation's Phong model.
#ifndef HYBRID_BRDF_GLSL
#define HYBRID_BRDF_GLSL
const float PI = 3.14159265358979;

vec3 fresnelSchlick(vec3 f0, float cosTheta) { return f0 + (1.0 - f0) * pow(1.0 - cosTheta, 5.0); }

// Radiance reflected towards v from light l with irradiance `light` (already times cos).
vec3 ggx(vec3 n, vec3 v, vec3 l, vec3 albedo, float metallic, float roughness) {
  vec3 h = normalize(v + l);
  float nl = max(dot(n, l), 0.0), nv = max(dot(n, v), 1e-4), nh = max(dot(n, h), 0.0), vh = max(dot(v, h), 0.0);
  float a = max(roughness * roughness, 2e-3);
  float a2 = a * a;
  float dn = nh * nh * (a2 - 1.0) + 1.0;
  float D = a2 / (PI * dn * dn);
  // Height-correlated Smith visibility, as in the glTF specification's appendix B.
  float V = 0.5 / max(nl * sqrt(nv * nv * (1.0 - a2) + a2) + nv * sqrt(nl * nl * (1.0 - a2) + a2), 1e-6);
  vec3 f0 = mix(vec3(0.04), albedo, metallic);
  vec3 F = fresnelSchlick(f0, vh);
  vec3 diffuse = (1.0 - F) * (1.0 - metallic) * albedo / PI;
  return (diffuse + F * D * V) * nl;
}

vec3 phong(vec3 n, vec3 v, vec3 l, vec3 albedo, float metallic, float roughness) {
  float nl = max(dot(n, l), 0.0);
  float shininess = 2.0 / max(roughness * roughness * roughness * roughness, 1e-4) - 2.0;
  vec3 r = reflect(-l, n);
  vec3 specular = mix(vec3(0.04), albedo, metallic) * pow(max(dot(r, v), 0.0), shininess) * (shininess + 2.0) / (2.0 * PI);
  return (albedo * (1.0 - metallic) / PI + specular) * nl;
}
#endif
