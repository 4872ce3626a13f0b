// Sphere tracing of the primary and reflection rays (two methods, sdf.method), plus the shadow and
// AO rays.
// Needs map() from the generated scene code. The rays march the map or one mesh field (FIELD_AT);
// AO samples SCENE_DISTANCE, which the lighting pass defines as the map and the mesh fields
// together (lib/mesh_field.glsl) when there are meshes.
#ifndef HYBRID_MARCH_GLSL
#define HYBRID_MARCH_GLSL
#ifndef SCENE_DISTANCE
#define SCENE_DISTANCE map
#endif

// What a ray marches: the SDF map, or (meshField, in the lighting pass with meshes) one mesh
// instance's field inside its box. The flag is a constant at every call site, so after inlining
// each march holds one of the two and no branch: llvmpipe runs both sides of any branch it keeps,
// and marching the map and each mesh apart (the first hit the nearest, the penumbra the least)
// takes every mesh lookup off the steps that the map's surfaces need and off the rays that miss a
// mesh's box. FIELD_AT gives (a bound, the distance as an estimate: soft shadows' penumbrae).
#ifdef MESH_FIELDS
#define FIELD_BEGIN                   \
  MeshInstance fieldMesh;             \
  if (meshField) {                    \
    fieldMesh = MESH_INSTANCE(instance); \
    vec2 inBox = meshInstanceSegment(fieldMesh, origin, dir); \
    tStart = max(tStart, inBox.x);    \
    tEnd = min(tEnd, inBox.y);        \
  }
#define FIELD_AT(p) (meshField ? meshInstanceDistanceAt(fieldMesh, p) : vec2(map(p)))
#define SHADOW_FIELD_AT(p) (meshField ? meshInstanceDistanceAt(fieldMesh, p) : vec2(SHADOW_MAP(p)))
#else
#define FIELD_BEGIN
#define FIELD_AT(p) vec2(map(p))
#define SHADOW_FIELD_AT(p) vec2(SHADOW_MAP(p))
#endif
// Shadow rays in a scene with glass march its opaque nodes (mapOpaque) and its glass apart
// (glassShadow): light passes through glass.
#ifdef TRANSMISSION
#define SHADOW_MAP mapOpaque
#else
#define SHADOW_MAP map
#endif

const int HIT_REFINE_STEPS = 3;

// Loops that end at the top of a turn (a count run out, the ray past its end) test it at the bottom
// of the turn before as well: on llvmpipe a loop turns again while any lane is active, and a turn
// in which every lane leaves at its top still runs its body under an empty mask (a map() or field
// lookup for nothing). The tests at the top stay, for the rays that take no turn.

// Where a ray from o along unit d can last meet the map's surfaces, at most tEnd: where it leaves
// the sphere that holds every bounded top-level node, or where it meets a top-level plane it heads
// for (from the plane's open side), whichever is later. Past it a march finds nothing: a ray into
// the sky ends there instead of stepping on until its step cap or the far plane.
float sceneRayEnd(vec3 o, vec3 d, float tEnd) {
  vec4 s = frame.sceneSphere;
  vec3 oc = o - s.xyz;
  float b = dot(oc, d), disc = b * b - dot(oc, oc) + s.w * s.w;
  float end = disc > 0.0 ? max(sqrt(disc) - b, 0.0) : 0.0;
  for (int i = 0; i < 2; ++i) {
    vec4 plane = frame.scenePlanes[i];
    float h = dot(o, plane.xyz) - plane.w, toward = -dot(d, plane.xyz);
    bool used = dot(plane.xyz, plane.xyz) > 0.0;
    end = used && h <= 0.0 ? tEnd : used && toward > 0.0 ? max(end, h / toward) : end;  // (inside it: no end)
  }
  // (A margin: the march's last step and its hit test reach a little past a surface. No early
  // return for an unknown extent, w < 0: on llvmpipe one made this pass seven times slower and
  // leaked memory every frame.)
  return s.w < 0.0 ? tEnd : min(tEnd, end * 1.001 + 1e-3);
}

struct Hit {
  bool hit;
  float t;      // on the surface (refined): depth and shading position
  float tStop;  // where the hit test passed: the pixel footprint's level of detail (normals)
  int steps;
};

#ifdef MARCH_PLAIN
// The baseline (sdf.method = plain): sphere tracing as Hart (1996) gives it, unit steps and a fixed
// epsilon (the caller passes epsPerMetre 0), no refinement; out of steps is a miss.
Hit marchField(vec3 origin, vec3 dir, float tStart, float tEnd, int maxSteps, float epsPerMetre, float epsMin, float omega,
              bool meshField, int instance) {
  FIELD_BEGIN
  Hit h = Hit(false, tStart, tStart, 0);
  float t = tStart;
  for (int i = 0; i < maxSteps && t <= tEnd; ++i) {
    float d = FIELD_AT(origin + dir * t).x;
    h.steps = i + 1;
    if (d < max(epsPerMetre * t, epsMin)) {
      h.hit = true;
      break;
    }
    t += d;
  }
  h.t = t;
  h.tStop = t;
  return h;
}
#else
// Enhanced sphere tracing (Keinert et al. 2014): steps over-relaxed by omega while the unbounding
// spheres of successive points overlap; when they do not (or the point is inside), the relaxed
// step may have passed a surface, so it is taken back to the plain step and relaxation stops.
// A hit when the distance drops below epsPerMetre * t (the cone of the pixel's footprint), so far
// surfaces stop no sooner than a pixel can resolve; out of steps (grazing rays crawl along a
// surface) within four footprints counts as a hit too. The stop lies up to an epsilon off the
// surface, along the ray epsilon / cos, far more than depth precision needs: secant steps on the
// distance along the ray close the gap (exact for a plane in one), and the iterate nearest the
// surface is kept (a rough field such as a fractal may not converge). A secant step may also jump
// across a thin solid to its far side, whose distance is as small: when the kept point lies beyond
// the stop point's own sphere step by more than two epsilons, the distance midway is taken, and a
// solid there (d < 0) means the stop point is kept instead.
// One loop holds every map() call: the scene's code is inlined once, not at each call site.
Hit marchField(vec3 origin, vec3 dir, float tStart, float tEnd, int maxSteps, float epsPerMetre, float epsMin, float omega,
              bool meshField, int instance) {
  FIELD_BEGIN
  Hit h = Hit(false, tStart, tStart, 0);
  float t = tStart;
  int refine = -1;  // -1 while marching, then the secant steps taken, then HIT_REFINE_STEPS + 1: the check
  float t0 = 0.0, d0 = 0.0, lo = 0.0, hi = 0.0, best = 0.0, bestD = 1e30, stopD = 0.0;
  float prevD = 0.0, step = 0.0;  // the last point's distance and the step taken from it
  float relax = omega;
  for (int i = 0; i < maxSteps + HIT_REFINE_STEPS + 3; ++i) {
    // Past the end: done, unless a relaxed step (rounded) got there, which must be checked first.
    if (refine < 0 && t > tEnd && step <= prevD) break;
    float d = FIELD_AT(origin + dir * t).x;
    if (refine < 0) {
      h.steps = min(i + 1, maxSteps);
      bool last = i >= maxSteps;  // after the last step, only the test
      if (relax > 1.0 && d + prevD < step && !last) {  // (d < 0 included)
        t += prevD - step;  // back to the unrelaxed step, which is safe
        step = prevD;
        relax = 1.0;
        continue;
      }
      float eps = max(epsPerMetre * t, epsMin);
      if (d < eps || (last && d < 4.0 * eps)) {
        h.hit = true;
        h.tStop = t;
        t0 = t, d0 = d, best = t, bestD = abs(d), stopD = d;
        lo = max(t - eps, tStart), hi = t + 1024.0 * eps;
        refine = 0;
        t = clamp(t + d, lo, hi);
        continue;
      }
      if (last) break;
      if (d > prevD) relax = omega;  // moving away from what stopped it: relax again
      prevD = d;
      step = d * relax;
      if (t + step > tEnd) step = max(d, tEnd - t);  // a relaxed step ends at tEnd, to be checked there
      t += step;
      // (The map's march keeps its exit at the top alone: its rays end by hits, nearly all, and the
      // test in every turn made the primary pass 3-7 % slower, paired, on default, helmet, fractals.)
      if (meshField && t > tEnd && step <= prevD) break;
      continue;
    }
    if (refine > HIT_REFINE_STEPS) {  // the check midway: a solid between the stop and the kept point
      if (d < 0.0) best = h.tStop, bestD = abs(stopD);
      break;
    }
    if (abs(d) < bestD) best = t, bestD = abs(d);
    if (refine >= HIT_REFINE_STEPS || abs(d0 - d) < 1e-20) {
      // Within the sphere step and two epsilons (an oblique surface's secant lands a little beyond
      // it): nothing crossed that a pixel could show.
      if (best <= h.tStop + max(stopD, 0.0) + 2.0 * max(epsPerMetre * h.tStop, epsMin)) break;
      refine = HIT_REFINE_STEPS + 1;
      t = 0.5 * (h.tStop + best);
      continue;
    }
    float t2 = clamp(t + d * (t - t0) / (d0 - d), lo, hi);
    t0 = t, d0 = d;
    t = t2;
    ++refine;
  }
  if (h.hit) {
    h.t = best;
    // Refined past the far plane or the raster depth: not this pixel's. And an out-of-steps stop
    // is a hit only if the refinement found the surface (a ray passing over one does not).
    // (Starting inside a solid is a hit at the near plane.)
    if (stopD <= 0.0 && !(bestD < max(epsPerMetre * best, epsMin))) h.t = h.tStop;
    h.hit = h.t <= tEnd && (stopD <= 0.0 || bestD < max(epsPerMetre * best, epsMin));
  } else {
    h.t = t;
    h.tStop = t;
  }
  return h;
}
#endif

// The primary march (and every ray of a pass without meshes): the map.
Hit march(vec3 origin, vec3 dir, float tStart, float tEnd, int maxSteps, float epsPerMetre, float epsMin, float omega) {
  return marchField(origin, dir, tStart, tEnd, maxSteps, epsPerMetre, epsMin, omega, false, 0);
}

// The map's normal from the tetrahedral difference (four map() calls instead of six), in a loop: each call
// site of map() inlines the whole scene, and compile time grows faster than the code.
vec3 sdfNormal(vec3 p, float h) {
  vec3 n = vec3(0.0);
  for (int i = 0; i < 4; ++i) {  // the corners (+--), (--+), (-+-), (+++)
    vec3 k = vec3(i == 0 || i == 3 ? 1.0 : -1.0, i >= 2 ? 1.0 : -1.0, i == 1 || i == 3 ? 1.0 : -1.0);
    n += k * map(p + k * h);
  }
  return normalize(n);
}

// Soft shadow with Quilez's improved penumbra (2018): estimates the closest approach between
// successive spheres, so the penumbra has no banding from the step pattern. `k` sets the sharpness
// (the light's size lowers it). Distances no nearer than the shaded point's own tangent plane
// (offset + t n.l) are the receiver itself, whose falloff n.l already gives: they do not darken, so
// a surface never self-shadows in terraces at grazing light, nor where the light nears a surface.
// The penumbra factor (0: hard shadow) of one field; softShadow combines the fields'. `nearest`:
// the estimated closest approach that sets it and its distance along the ray, (dd, t - y) ((0, t)
// for a hit, x 1e30 for none), from which a receiver farther back along the ray takes its own
// penumbra (the meshes' light maps, lib/mesh_field.glsl), and (z) where the march stopped.
float shadowPenumbra(vec3 origin, vec3 n, float offset, vec3 dir, float tStart, float tEnd, float k, int maxSteps,
                     bool meshField, int instance, bool lightBeyondEnd, out vec3 nearest) {
  float tLight = tEnd;
  FIELD_BEGIN
  float res = 1.0;
  nearest = vec3(1e30, 0.0, tStart);
  float nearestRatio = 1e30;
  float t = tStart;
  float prev = 1e20;
  float nl = dot(n, dir);
  // The light itself: where the march ends varies from pixel to pixel with its step pattern, so the
  // penumbra of what lies near the light is taken at the light, not at the last sample (the
  // loop's last iteration, so that map() has one call site). A mesh's march ends at its box.
  for (int i = 0;; ++i) {
    bool atLight = t >= tEnd;
    if (atLight ? (meshField || tEnd >= 1e6 || lightBeyondEnd) : i >= maxSteps) break;
    // The step's distance (a bound) and the penumbra's (an estimate: a mesh field's bound far from
    // its narrow band is not one).
    vec2 both = SHADOW_FIELD_AT(origin + dir * (atLight ? tLight : t));
    float d = both.x, e = both.y;
    if (atLight) {
      if (e < 0.9 * (offset + tLight * nl)) res = min(res, k * e / tLight);
      break;
    }
    if (d < 1e-5 * max(1.0, t)) {
      nearest = vec3(0.0, t, t);
      return 0.0;
    }
    // (A distance that more than doubles in one step breaks the spheres' geometry: a field that is
    // a bound only, as the culling grid's is across cells. The plain estimate then.)
    float y = e < 2.0 * prev ? e * e / (2.0 * prev) : 0.0;
    float dd = sqrt(max(e * e - y * y, 0.0));
    float ratio = dd / max(t - y, 1e-6);
    bool counts = e < 0.9 * (offset + t * nl);
    res = counts ? min(res, k * ratio) : res;
    nearest.xy = counts && ratio < nearestRatio ? vec2(dd, t - y) : nearest.xy;
    nearestRatio = counts ? min(nearestRatio, ratio) : nearestRatio;
    prev = e;
    t += d;
    if (t >= tEnd ? (meshField || tEnd >= 1e6 || lightBeyondEnd) : i + 1 >= maxSteps) break;
  }
  nearest.z = t;
  return clamp(res, 0.0, 1.0);
}
float shadowPenumbra(vec3 origin, vec3 n, float offset, vec3 dir, float tStart, float tEnd, float k, int maxSteps,
                     bool meshField, int instance, bool lightBeyondEnd) {
  vec3 unused;
  return shadowPenumbra(origin, n, offset, dir, tStart, tEnd, k, maxSteps, meshField, instance, lightBeyondEnd, unused);
}

// The soft shadow toward light `light`, tMax away, from a point of `object` (the G-buffer's aux.w):
// every mesh instance's field inside its box first (short marches, none for a ray that misses the
// box), then the map unless a mesh already hid the light, up to where the scene ends (sceneRayEnd:
// the light is then beyond it). With MESH_LIGHT_MAPS an instance's light map in place of its
// march; on the instance's own pixels after MESH_OWN_STEPS steps of it (its self-shadows are
// finer than its map: creases and thin parts' shadows a voxel wide).
// (Measured on the helmet, interactive: PSNR still, fly:2's worst frame, and the lighting's time
// over the pass without fields, the median of four processes, alternated: 0 steps 38.87 dB,
// 29.84 dB, +3.50 ms; 1 step 40.31, 30.36, +3.80; 2 steps 40.32, 30.36, +3.93; 3 steps 40.35,
// 30.36, +3.98. One step takes the creases' shadows; the steps after it add nothing visible.)
const int MESH_OWN_STEPS = 1;
#ifdef TRANSMISSION
// What the glass lets through toward the light, marched apart from the opaque nodes. A ray that
// meets it passes the material's transmission times what Fresnel (Schlick, at the entry's angle,
// in and out) lets through: a glass ball's shadow is light, with a dark rim where the light grazes
// it. A ray that passes near it takes the penumbra as opaque shapes give it (dark toward the rim).
// (The light the glass focuses, its caustic, is not drawn.)
float glassShadow(vec3 origin, vec3 dir, float tStart, float tEnd, float k, int maxSteps) {
  // Within the sphere holding the glass, grown by half for the penumbra of the rays that pass near
  // it (a ray that misses it marches none).
  vec4 s = frame.glassSphere;
  if (s.w >= 0.0) {
    vec3 oc = origin - s.xyz;
    float b = dot(oc, dir), disc = b * b - dot(oc, oc) + 2.25 * s.w * s.w, r = sqrt(max(disc, 0.0));
    tStart = max(tStart, -b - r);
    tEnd = disc < 0.0 ? tStart : min(tEnd, -b + r);
  }
  float res = 1.0, t = tStart;
  vec2 g = vec2(1e30, 0.0);
  bool hit = false;
  for (int i = 0; i < maxSteps && t < tEnd; ++i) {
    g = mapGlass(origin + dir * t);
    hit = g.x < 1e-4 * max(1.0, t);
    if (hit) break;
    res = min(res, k * g.x / max(t, 1e-6));
    t += g.x;
  }
  // The entry's shading after the loop, once a ray: in its body, every step of every ray near the
  // glass paid for the normal's four taps (llvmpipe runs a branch's code under a mask; the course's
  // lighting took 1 ms more).
  vec3 p = origin + dir * t;
  const vec2 h = vec2(1e-3, -1e-3);  // (the tetrahedron's four taps)
  vec3 normal = normalize(h.xyy * mapGlass(p + h.xyy).x + h.yyx * mapGlass(p + h.yyx).x +
                          h.yxy * mapGlass(p + h.yxy).x + h.xxx * mapGlass(p + h.xxx).x);
  vec4 glass = MATERIAL(3 * int(g.y) + 2);  // (transmission, ior)
  float f0 = (glass.y - 1.0) / (glass.y + 1.0);
  f0 *= f0;
  float c = 1.0 - abs(dot(normal, dir));
  float fresnel = f0 + (1.0 - f0) * c * c * c * c * c;
  return hit ? glass.x * (1.0 - fresnel) * (1.0 - fresnel) : res;
}
#endif
float softShadow(vec3 origin, vec3 n, float offset, vec3 dir, float tMin, float tMax, float k, int maxSteps, int light,
                 float object) {
  float res = 1.0;
#ifdef MESH_FIELDS
  for (int i = 0; i < MESH_INSTANCES; ++i)
#if defined(MESH_SHADOW_MAPS_ONLY)
    // (A tile with no mesh pixel and no map stale, shaders/lighting_tiles.comp.glsl: no ray starts
    // on an instance's surface, so none takes a step of its field. On llvmpipe a loop's body runs
    // once even where every pixel's count is 0: here it is not compiled at all.)
    res = min(res, meshLightMapShadow(i, light, origin, dir, tMin, tMax, k));
#elif defined(MESH_LIGHT_MAPS)
  {
    // (A stale map, texel 9.w: the instance or its light is moving; its field is marched whole.)
    vec4 lattice = MESH_LATTICE(i);
    vec3 stopped;
    float near = shadowPenumbra(origin, n, offset, dir, tMin, tMax, k,
                                lattice.w > 0.0 ? maxSteps : lattice.z == object ? MESH_OWN_STEPS : 0, true, i, false, stopped);
    res = min(res, min(near, lattice.w > 0.0 ? 1.0 : meshLightMapShadow(i, light, origin, dir, stopped.z, tMax, k)));
  }
#else
    res = min(res, shadowPenumbra(origin, n, offset, dir, tMin, tMax, k, maxSteps, true, i, false));
#endif
#endif
  float tEnd = sceneRayEnd(origin, dir, tMax);
  res = min(res, shadowPenumbra(origin, n, offset, dir, tMin, tEnd, k, res > 0.0 ? maxSteps : 0, false, 0, tEnd < tMax));
#ifdef TRANSMISSION
  res = min(res, glassShadow(origin, dir, tMin, tEnd, k, res > 0.0 ? maxSteps : 0));
#endif
  return res * res * (3.0 - 2.0 * res);
}

// Ambient occlusion marched along the normal (Evans 2006 / Quilez): samples at growing distances,
// each weighted by how much nearer the scene is than the sample point.
float normalAO(vec3 p, vec3 n, int samples, float reach) {
  float occlusion = 0.0;
  float weight = 1.0;
  float total = 0.0;
  for (int i = 1;; ++i) {
    float h = reach * float(i) / float(samples);
    float d = SCENE_DISTANCE(p + n * h);
    occlusion += weight * clamp(h - d, 0.0, h) / h;
    total += weight;
    weight *= 0.7;
    if (i >= samples) break;
  }
  return clamp(1.0 - occlusion / total, 0.0, 1.0);
}
#endif
