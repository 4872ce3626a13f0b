// The meshes' distance fields as the lighting pass's secondary rays see them: every drawn
// instance's (lib/brick_field.glsl holds the format), with the SDF map.
#ifndef HYBRID_MESH_FIELD_GLSL
#define HYBRID_MESH_FIELD_GLSL

// (MESH_INSTANCES, the count, is compiled in, and the header comes from the frame uniforms: a
// loop to a count read from the texel buffer, at every distance the rays take, made the lighting
// pass 1.9x slower on llvmpipe.)
// Secondary rays from a mesh's own surface start this far out: its field is half a voxel off.
float meshFieldSurfaceOffset() { return 2.0 * frame.meshFields.y; }

// Where instance i's record starts (the mesh shapes' come first).
int meshInstanceRecord(int i) { return 1 + MESH_RECORD_TEXELS * (int(frame.meshFields.z) + i); }

// Instance i's distance at p (world, relative to the render origin), in world units, as
// brickFieldDistance's pair.
vec2 meshInstanceDistance(int i, vec3 p) {
  int b = meshInstanceRecord(i);
  vec4 p4 = vec4(p, 1.0);
  vec3 q = vec3(dot(texelFetch(meshInstances, b), p4), dot(texelFetch(meshInstances, b + 1), p4),
                dot(texelFetch(meshInstances, b + 2), p4));
  return brickFieldDistance(b, q) * texelFetch(meshInstances, b + 5).w;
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

// What the lighting pass's rays march: the SDF map and the meshes alike; and for soft shadows,
// with the distance as an estimate beside it.
float sceneDistance(vec3 p) { return min(map(p), meshFieldNearest(p).x); }
vec2 sceneShadowDistance(vec3 p) {
  float m = map(p);
  vec3 mesh = meshFieldNearest(p);
  return vec2(min(m, mesh.x), min(m, mesh.z));
}
#define SCENE_DISTANCE sceneDistance
#define SCENE_SHADOW_DISTANCE sceneShadowDistance

#endif
