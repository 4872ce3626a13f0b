// The meshes' distance fields as the lighting pass's secondary rays see them: every drawn
// instance's (lib/brick_field.glsl holds the format), with the SDF map.
#ifndef HYBRID_MESH_FIELD_GLSL
#define HYBRID_MESH_FIELD_GLSL
#include "lib/mesh_instances.glsl"

// (MESH_INSTANCES, the count, is compiled in, and the header comes from the frame uniforms: a
// loop to a count read from the texel buffer, at every distance the rays take, made the lighting
// pass 1.9x slower on llvmpipe.)
// Secondary rays from a mesh's own surface start this far out: its field is half a voxel off.
float meshFieldSurfaceOffset() { return 2.0 * frame.meshFields.y; }

// The instance's distance at p (world, relative to the render origin), in world units, as
// brickDistance's pair.
vec2 meshInstanceDistanceAt(MeshInstance m, vec3 p) {
  vec4 p4 = vec4(p, 1.0);
  vec3 q = vec3(dot(m.row0, p4), dot(m.row1, p4), dot(m.row2, p4));
  return brickDistance(m.field, q) * m.field.first.w;
}
#ifdef MESH_LIGHT_MAPS
// Instance i's light maps (render/mesh_light_maps.cpp): per light, at each point of a lattice over
// its box, the closest approach of its field on the way to the light that sets the penumbra there;
// a texel holds a point with its +x, +y and +xy neighbours (two fetches a trilinear lookup). Its
// record's texel 9: (the lattice's spacing in voxels, its first texel, the instance's object as the
// G-buffer has it, 1 while its maps are stale: render/mesh_light_maps.cpp), a map per light after it.
layout(set = 0, binding = BINDING_MESH_LIGHT_MAP) uniform usamplerBuffer meshLightMap;  // (RG32UI)
vec4 meshLightLattice(int i) { return texelFetch(meshInstances, meshInstanceRecord(i) + 9); }
#endif
// A few instances' records are read once per pixel (loadMeshInstances, at the start of the
// lighting pass) rather than at every ray's start: on llvmpipe a fetch is dear.
#if MESH_INSTANCES > 0 && MESH_INSTANCES <= 4
MeshInstance cachedMeshInstances[MESH_INSTANCES];
#ifdef MESH_LIGHT_MAPS
vec4 cachedMeshLattices[MESH_INSTANCES];
#define MESH_LATTICE(i) cachedMeshLattices[i]
#endif
void loadMeshInstances() {
  for (int i = 0; i < MESH_INSTANCES; ++i) {
    cachedMeshInstances[i] = meshInstance(i);
#ifdef MESH_LIGHT_MAPS
    cachedMeshLattices[i] = meshLightLattice(i);
#endif
  }
}
#define MESH_INSTANCE(i) cachedMeshInstances[i]
#else
void loadMeshInstances() {}
#define MESH_INSTANCE(i) meshInstance(i)
#define MESH_LATTICE(i) meshLightLattice(i)
#endif

vec2 meshInstanceDistance(int i, vec3 p) { return meshInstanceDistanceAt(MESH_INSTANCE(i), p); }

// A light map's two values (unorm8 each): the closest approach over 16 voxels (a field's estimate
// is its narrow band's, never that far: 1 means none) and the square root of its distance along
// the ray over the box's diagonal (finer near the start, where a receiver's penumbra is sharpest).
vec2 meshLightMapRange(MeshInstance m) {
  float toWorld = m.field.box.w * m.field.first.w;
  return vec2(16.0, length(m.field.cells.xyz * 8.0)) * toWorld;
}
vec2 meshLightMapEncode(MeshInstance m, vec2 nearest) {
  vec2 range = meshLightMapRange(m);
  return vec2(clamp(nearest.x / range.x, 0.0, 1.0), sqrt(clamp(nearest.y / range.y, 0.0, 1.0)));
}
// The instance's surface normal at p (on its surface): the gradient of its field's trilinear
// sample, one lookup instead of a difference's four (the gradient of a world point is the
// world-to-local rows' transpose times the local one).
vec3 meshInstanceNormal(int i, vec3 p) {
  MeshInstance m = MESH_INSTANCE(i);
  vec4 p4 = vec4(p, 1.0);
  vec3 g;
  brickDistance(m.field, vec3(dot(m.row0, p4), dot(m.row1, p4), dot(m.row2, p4)), g);
  vec3 n = m.row0.xyz * g.x + m.row1.xyz * g.y + m.row2.xyz * g.z;
  return n / max(length(n), 1e-20);
}

// The nearest instance: its distance (a bound), which it is (-1: none), and the distance as an
// estimate (see meshInstanceDistance).
vec3 meshFieldNearest(vec3 p) {
  vec3 best = vec3(1e30, -1.0, 1e30);
  for (int i = 0; i < MESH_INSTANCES; ++i) {
    vec2 d = meshInstanceDistance(i, p);
    if (d.x < best.x) best.xy = vec2(d.x, float(i));
    best.z = min(best.z, d.y);
  }
  return best;
}

#ifdef MESH_LIGHT_MAPS
// Map `map` of instance i at local point q (clamped into its box): the closest approach and its
// distance along the ray, world units, trilinear from two fetches.
vec2 meshLightMapAt(int i, int map, vec3 q) {
  MeshInstance m = MESH_INSTANCE(i);
  vec4 lattice = MESH_LATTICE(i);
  float spacing = lattice.x;
  ivec3 n = ivec3(m.field.cells.xyz * (8.0 / spacing)) + 1;
  vec3 u = clamp((q - m.field.box.xyz) / (m.field.box.w * spacing), vec3(0.0), vec3(n - 1) - 0.001);
  ivec3 i0 = ivec3(u);
  vec3 f = u - vec3(i0);
  int at = int(lattice.y) + map * n.x * n.y * n.z + i0.x + n.x * (i0.y + n.y * i0.z);
  uvec2 z0 = texelFetch(meshLightMap, at).xy, z1 = texelFetch(meshLightMap, at + n.x * n.y).xy;
  // Each a vec4 of the four points at z (x, +x, +y, +xy): approach, then distance.
  vec4 e0 = unpackUnorm4x8(z0.x), e1 = unpackUnorm4x8(z1.x), d0 = unpackUnorm4x8(z0.y), d1 = unpackUnorm4x8(z1.y);
  vec4 alongX = mix(vec4(e0.xz, e1.xz), vec4(e0.yw, e1.yw), f.x), distX = mix(vec4(d0.xz, d1.xz), vec4(d0.yw, d1.yw), f.x);
  vec4 alongY = mix(vec4(alongX.xz, distX.xz), vec4(alongX.yw, distX.yw), f.y);  // (e at z0, z1, d at z0, z1)
  vec2 encoded = mix(alongY.xz, alongY.yw, f.z);
  return vec2(encoded.x, encoded.y * encoded.y) * meshLightMapRange(m);
}

// What a shadow ray from origin along dir, from tStart to tEnd, with sharpness k, takes of
// instance i toward light `light`: the map where the ray starts in the box or enters it, the
// approach it holds seen from the ray's origin (the penumbra k dd / t of the march, t counted from
// the origin); 1 where the ray misses the box or the map holds no approach (its range's end).
float meshLightMapShadow(int i, int light, vec3 origin, vec3 dir, float tStart, float tEnd, float k) {
  MeshInstance m = MESH_INSTANCE(i);
  vec3 o = meshInstanceLocal(m, origin), d = meshInstanceLocalDirection(m, dir);
  vec2 inBox = meshInstanceSegmentLocal(m, o, d);
  float t = max(inBox.x, tStart);
  vec2 nearest = meshLightMapAt(i, light, o + d * t);
  float shadow = nearest.x < 0.999 * meshLightMapRange(m).x ? clamp(k * nearest.x / max(t + nearest.y, 1e-6), 0.0, 1.0) : 1.0;
  return t <= min(inBox.y, tEnd) ? shadow : 1.0;
}
#endif

// What AO samples: the SDF map and the meshes alike. (The shadow and reflection rays march each
// instance apart, inside its box, and the map apart: lib/march.glsl's fields; a reflection hit's
// normal is its own field's.)
float sceneDistance(vec3 p) { return min(map(p), meshFieldNearest(p).x); }
#define SCENE_DISTANCE sceneDistance

#endif
