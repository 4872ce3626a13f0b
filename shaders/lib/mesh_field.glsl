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
// A few instances' records are read once per pixel (loadMeshInstances, at the start of the
// lighting pass) rather than at every ray's start: on llvmpipe a fetch is dear.
#if MESH_INSTANCES > 0 && MESH_INSTANCES <= 4
MeshInstance cachedMeshInstances[MESH_INSTANCES];
void loadMeshInstances() {
  for (int i = 0; i < MESH_INSTANCES; ++i) cachedMeshInstances[i] = meshInstance(i);
}
#define MESH_INSTANCE(i) cachedMeshInstances[i]
#else
void loadMeshInstances() {}
#define MESH_INSTANCE(i) meshInstance(i)
#endif

vec2 meshInstanceDistance(int i, vec3 p) { return meshInstanceDistanceAt(MESH_INSTANCE(i), p); }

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

// What AO samples: the SDF map and the meshes alike. (The shadow and reflection rays march each
// instance apart, inside its box, and the map apart: lib/march.glsl's fields; a reflection hit's
// normal is its own field's.)
float sceneDistance(vec3 p) { return min(map(p), meshFieldNearest(p).x); }
#define SCENE_DISTANCE sceneDistance

#endif
