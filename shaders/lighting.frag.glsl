// Lighting pass (a fragment shader over the whole target, storing to images), the same for every surface: direct light with soft shadows, ambient occlusion and
// a mirror reflection ray, all marched against the scene's distance. The scene header is prepended.
// (Early depth tests: the draw is tested to the pixels where something was hit, and a failed test
// skips the shader; it stores to images, which would otherwise make the test late.)
layout(early_fragment_tests) in;
#include "lib/camera.glsl"
#include "lib/march.glsl"
#include "lib/lights.glsl"
#include "lib/brdf.glsl"
#include "lib/sky.glsl"

layout(set = 0, binding = BINDING_DEPTH) uniform sampler2D depthTex;
layout(set = 0, binding = BINDING_GALBEDO) uniform sampler2D gAlbedo;
layout(set = 0, binding = BINDING_GNORMAL) uniform sampler2D gNormal;
layout(set = 0, binding = BINDING_GEMISSIVE) uniform sampler2D gEmissive;
layout(set = 0, binding = BINDING_GAUX) uniform sampler2D gAux;
#ifdef GLASS_PASS
layout(set = 0, binding = BINDING_HDR, rgba16f) uniform image2D hdrOut;  // (read: the lit surface, mixed in)
#else
layout(set = 0, binding = BINDING_HDR, rgba16f) uniform writeonly image2D hdrOut;
layout(set = 0, binding = BINDING_REFLECTION, rgba16f) uniform writeonly image2D reflectionOut;
#endif

vec3 surface(vec3 n, vec3 v, vec3 l, vec3 albedo, float metallic, float roughness) {
#ifdef LIGHTING_PHONG
  return phong(n, v, l, albedo, metallic, roughness);
#else
  return ggx(n, v, l, albedo, metallic, roughness);
#endif
}

// Direct light from every light at p; shadowed when `shadows`, the shadow rays starting at shadowStart.
vec3 directLight(vec3 p, vec3 origin, float offset, vec3 n, vec3 v, vec3 albedo, float metallic, float roughness, bool shadows,
                 float shadowStart, float object) {
  vec3 sum = vec3(0.0);
  int count = int(frame.skyGround.w), sun = -1;  // (sun: which directional light this is, for the clouds' light maps)
  for (int i = 0; i < count; ++i) {
    GpuLight light = frame.lights[i];
    LightRay toLight = lightRay(light, p);
    vec3 l = toLight.dir;
    float dist = toLight.dist;
    bool directional = light.positionOrDirection.w == LIGHT_DIRECTIONAL;
    vec3 radiance = light.colorRadius.rgb / (directional ? 1.0 : max(dist * dist, 1e-4));
    if (directional) ++sun;
    // (No `continue` for a light behind the surface: a lane that continues reaches the next turn's
    // test, and the loop's exit at the bottom, lib/march.glsl, would wait a turn for it.)
    if (dot(n, l) > 0.0) {
      float s = 1.0;
#ifdef SHADOWS
      if (shadows) s = softShadow(origin, n, offset, l, shadowStart, dist, toLight.k, int(frame.shadow.x), i, object);
#ifdef CLOUD_VOLUMES
      // (A surface's light path crosses a whole cloud: twice a cloud sample's steps toward the light.)
      if (shadows && light.positionOrDirection.w == LIGHT_DIRECTIONAL)
        s *= cloudsTransmittance(origin, l, sun, CLOUD_VOLUMES, 2 * int(frame.clouds.z));
#endif
#endif
      sum += surface(n, v, l, albedo, metallic, roughness) * radiance * s;
    }
    if (i + 1 >= count) break;  // (the loop's test, a turn early: lib/march.glsl)
  }
  return sum;
}

// What a secondary ray from `origin` along `r` sees: the nearest surface (each mesh instance's
// field inside its box, then the map up to the nearest mesh hit), lit directly without shadows,
// with its sky light diffuse and (so a metal seen in a mirror is not black) specular; else the sky.
vec3 traceBounce(vec3 origin, vec3 r, float rayStart, out bool hit) {
  int steps = int(frame.shadow.z);
  float tEnd = frame.march.z, epsMin = max(frame.tracer.y, 1e-5);
  Hit h = Hit(false, tEnd, tEnd, 0);
  int meshHit = -1;
#ifdef MESH_FIELDS
  for (int i = 0; i < MESH_INSTANCES; ++i) {
    Hit m = marchField(origin, r, rayStart, tEnd, int(frame.meshFields.w), frame.tracer.x, epsMin, frame.tracer.z, true, i);
    if (m.hit) h = m, tEnd = m.t, meshHit = i;
  }
#endif
  Hit sdfHit = march(origin, r, rayStart, sceneRayEnd(origin, r, tEnd), steps, frame.tracer.x, epsMin, frame.tracer.z);
  if (sdfHit.hit) h = sdfHit, meshHit = -1;
  hit = h.hit;
  if (!h.hit) return skyColor(r);
  vec3 q = origin + r * h.t;
  float normalStep = max(frame.march.w * h.t, 1e-4);
  int m = int(mapMaterial(q).y);
  vec4 cm = MATERIAL(3 * m);
  vec4 er = MATERIAL(3 * m + 1);
#ifdef MESH_FIELDS
  if (meshHit >= 0) {  // a mesh hit: its flat material (the field keeps no texture)
    int b = meshInstanceRecord(max(meshHit, 0));
    cm = texelFetch(meshInstances, b + 6);
    er = vec4(0.0, 0.0, 0.0, texelFetch(meshInstances, b + 7).x);
  }
#endif
  vec3 qn = sdfNormal(q, normalStep);
#ifdef MESH_FIELDS
  if (meshHit >= 0) qn = meshInstanceNormal(max(meshHit, 0), q);
#endif
  vec3 f0 = mix(vec3(0.04), cm.rgb, cm.a);
  vec3 rr = reflect(r, qn);
  return directLight(q, q + qn * 1e-3, 1e-3, qn, -r, cm.rgb, cm.a, er.w, false, 0.0, -1.0) +
         cm.rgb * (1.0 - cm.a) * skyColor(qn) * frame.ambientOcclusion.z +
         fresnelSchlick(f0, max(dot(qn, -r), 0.0)) * skyColor(rr) + er.rgb;
}

#ifdef TRANSMISSION
// Through a glass shape: refracted in at p, marched inside (on the negated distance) to where it
// leaves, refracted out (past the critical angle: reflected, and taken as leaving there), then what
// that ray sees. Fresnel's reflected share is the reflection pass's; this is the rest.
vec3 throughGlass(vec3 p, vec3 dir, vec3 n, float ior, float offset) {
  vec3 t = refract(dir, n, 1.0 / ior);
  vec3 x = p - n * offset;
  // Inside, the nearest surface is at first the one just entered: steps of the distance alone would
  // creep away from it. So a step is at least a quarter of the way come (the steps grow
  // geometrically); a step that lands outside is halved back onto the surface.
  float inside = 0.0, s = 0.0, eps = 0.25 * offset;
  for (int i = 0; i < 48; ++i) {
    float d = -map(x + t * s);
    if (d < 0.0) break;  // past the exit: it lies in (inside, s]
    inside = s;
    if (d < eps) break;
    s += max(d, 0.25 * s + offset);
  }
  for (int i = 0; i < 8 && s - inside > eps; ++i) {
    float mid = 0.5 * (inside + s);
    if (-map(x + t * mid) >= 0.0) inside = mid;
    else s = mid;
  }
  vec3 exitPoint = x + t * inside;
  vec3 outward = sdfNormal(exitPoint, max(offset, 1e-4));
  vec3 leaving = refract(t, -outward, ior);
  if (dot(leaving, leaving) == 0.0) leaving = reflect(t, -outward);
  bool hit;
  vec3 seen = traceBounce(exitPoint + outward * 2.0 * offset, normalize(leaving), 0.0, hit);
  return seen * (1.0 - fresnelSchlick(vec3(0.04), max(dot(n, -dir), 0.0)));
}
#endif

// Secondary rays start off the surface by a few hit epsilons, so they do not re-hit it.
float secondaryOffset(float depth, vec3 ray) { return max(4.0 * frame.march.y * frame.march.w * depth * length(ray), 1e-4); }

#ifdef GLASS_PASS
// The glass pass (after the lighting, over the screen rectangle of the transmissive nodes only: on
// llvmpipe a branch does not skip code, so the refraction lives in a shader of its own): the light
// through the glass, tinted by its colour, in place of that share of the lit surface.
void main() {
#ifdef MESH_FIELDS
  loadMeshInstances();
#endif
  ivec2 px = ivec2(gl_FragCoord.xy);
  vec4 aux = texelFetch(gAux, px, 0);
  if (!((aux.x == LAYER_SDF || aux.x == LAYER_SPLAT) && transmissiveRoot(aux.w))) return;
  vec3 ray = pixelRay(vec2(outputPixel(px)));
  vec3 dir = normalize(ray);
  vec3 n = normalize(texelFetch(gNormal, px, 0).xyz);
  float depth = linearDepth(texelFetch(depthTex, px, 0).r);
  vec3 p = frame.cameraPosition.xyz + ray * depth;
  vec4 glass = MATERIAL(3 * int(mapMaterial(p).y) + 2);
  if (glass.x <= 0.0) return;
  vec4 lit = imageLoad(hdrOut, px);
  vec3 through = throughGlass(p, dir, n, glass.y, secondaryOffset(depth, ray)) * texelFetch(gAlbedo, px, 0).rgb +
                 texelFetch(gEmissive, px, 0).rgb;
  imageStore(hdrOut, px, vec4(mix(lit.rgb, through, glass.x), lit.a));
}
#else
void main() {
#ifdef MESH_FIELDS
  loadMeshInstances();
#endif
  ivec2 px = ivec2(gl_FragCoord.xy);  // this pass's pixel; the ray is its output pixel's
  vec3 ray = pixelRay(vec2(outputPixel(px)));
  vec3 dir = normalize(ray);
  vec4 aux = texelFetch(gAux, px, 0);
  if (aux.x == LAYER_SKY) {
    imageStore(hdrOut, px, vec4(skyColor(dir), 1.0));
    imageStore(reflectionOut, px, vec4(0.0));
    return;
  }
  vec4 albedoMetallic = texelFetch(gAlbedo, px, 0);
  vec4 normalRoughness = texelFetch(gNormal, px, 0);
  vec4 emissiveAO = texelFetch(gEmissive, px, 0);
  if (dot(normalRoughness.xyz, normalRoughness.xyz) == 0.0) {  // unlit (a glTF line): its colour is its emission
    imageStore(hdrOut, px, vec4(emissiveAO.rgb, 1.0));
    imageStore(reflectionOut, px, vec4(0.0));
    return;
  }
  vec3 n = normalize(normalRoughness.xyz);
  vec3 albedo = albedoMetallic.rgb;
  float metallic = albedoMetallic.a, roughness = normalRoughness.w;
  float depth = linearDepth(texelFetch(depthTex, px, 0).r);
  vec3 p = frame.cameraPosition.xyz + ray * depth;
  vec3 v = -dir;
  float offset = secondaryOffset(depth, ray);
  vec3 origin = p + n * offset;
  // On a rough field (a fractal) the surface point can sit in a crevice the normal does not
  // face out of: push the origin out until it is clear of the surface by the offset.
  // (One step, one map() call site: every call site inlines the whole scene.)
  float clearance = map(origin);
  if (clearance < 0.5 * offset) origin += n * (offset - clearance);

  bool mesh = aux.x == LAYER_MESH;
  // A mesh's own distance field is up to half a voxel off its surface: its rays start clear of it.
#ifdef MESH_FIELDS
  float rayStart = mesh ? meshFieldSurfaceOffset() : 0.0;
#else
  float rayStart = 0.0;
#endif
  vec3 color = directLight(p, origin, offset, n, v, albedo, metallic, roughness, true, rayStart, aux.w);

  float ao = mesh ? emissiveAO.a : 1.0;  // a mesh's occlusion texture
#if defined(AO_NORMAL)
  ao *= normalAO(origin, n, int(frame.ambientOcclusion.x), frame.ambientOcclusion.y);
#elif defined(AO_FAST)
  if (!mesh) ao = emissiveAO.a;  // from the primary march's step count
#endif
  // Diffuse sky light, occluded; the specular part comes from the reflection (resolve pass).
  color += albedo * (1.0 - metallic) * skyColor(n) * frame.ambientOcclusion.z * ao;
  color += emissiveAO.rgb;

  vec3 r = reflect(dir, n);
  vec3 reflected = skyColor(r);
  // (REFLECTION_SKY: reflections are on, but none of the pixels this shader draws marches one: the
  // lighting's tiles without, render/lighting_pass.cpp. They see the sky, as a ray that leaves.)
#if defined(REFLECTIONS) || defined(REFLECTION_SKY)
  bool reflectionHit = false;
#ifdef REFLECTIONS
  // (Rougher than reflection.max_roughness: the ray starts past its end, so none of its march is
  // taken; the resolve blurs such a surface's reflection most, and it stays the sky's.)
  bool marched = roughness <= frame.options.y;
  reflected = traceBounce(origin, r, marched ? rayStart : 2.0 * frame.march.z, reflectionHit);
#endif
#ifdef CLOUD_VOLUMES
  // A reflection ray that leaves the scene sees the clouds in the sky: from the clouds' sky map
  // (clouds_sky.comp.glsl), or the volumes marched over the sky as a primary ray marches them (the
  // rays that hit a surface march none).
#ifdef CLOUD_SKY_MAP
  // (Parallax: the map is seen from its eye; the reflected ray meets the clouds on a sphere of
  // their distance around it, and the map is read in the direction of that point.)
  vec3 fromEye = origin - frame.cloudSkyEye.xyz;
  float b = dot(fromEye, r), radius = frame.cloudAmbient.w;
  vec3 seen = fromEye + r * (sqrt(max(b * b - dot(fromEye, fromEye) + radius * radius, 0.0)) - b);
  vec2 uv = cloudSkyUv(normalize(seen));
  vec4 clouds = all(greaterThanEqual(uv, vec2(0.0))) && all(lessThanEqual(uv, vec2(1.0))) ? texture(cloudSky, uv) : vec4(0, 0, 0, 1);
  if (!reflectionHit) reflected = reflected * clouds.a + clouds.rgb;
#else
  CloudLight cl = marchClouds(origin, r, reflectionHit ? 0.0 : frame.march.z, 0.5);  // (a hit: none crossed, T = 1)
  reflected = reflected * cl.transmittance + cl.inscattered;
#endif
#endif
#endif
  imageStore(hdrOut, px, vec4(color, 1.0));
  imageStore(reflectionOut, px, vec4(reflected * ao, 1.0));
}
#endif
