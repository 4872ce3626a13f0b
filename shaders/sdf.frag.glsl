// SDF pass: sphere-trace each pixel from the near plane and write the G-buffer and the depth, which
// goes through the same projection matrix as the meshes (DESIGN.md's depth contract).
// The scene header (bindings, P[], map(), mapMaterial()) is prepended at run time.
#include "lib/camera.glsl"
#include "lib/march.glsl"

layout(set = 0, binding = BINDING_RASTER_DEPTH) uniform sampler2D rasterDepth;
#ifdef CONE_START
layout(set = 0, binding = BINDING_CONE_START) uniform sampler2D coneStart;  // free of surfaces up to it
#endif
#ifdef SAMPLED_PIXELS
// Below render scale 1 this pass writes a grid of its own, one output pixel per block: where the
// mesh is nearer, the mesh G-buffer's values at that pixel (so the composite is the output's).
layout(set = 0, binding = BINDING_GALBEDO) uniform sampler2D meshAlbedo;
layout(set = 0, binding = BINDING_GNORMAL) uniform sampler2D meshNormal;
layout(set = 0, binding = BINDING_GEMISSIVE) uniform sampler2D meshEmissive;
layout(set = 0, binding = BINDING_GAUX) uniform sampler2D meshAux;
#endif

layout(location = 0) out vec4 outAlbedo;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out vec4 outEmissive;
layout(location = 3) out vec4 outAux;

void main() {
  ivec2 px = outputPixel(ivec2(gl_FragCoord.xy));
  vec2 pixel = vec2(px);
  vec3 ray = pixelRay(pixel);
  float rayLength = length(ray);
  vec3 dir = ray / rayLength;
  vec3 origin = frame.cameraPosition.xyz;
  // Distances along the unit ray: view depth z is t / rayLength.
  float tNear = frame.cameraUp.w * rayLength;
#ifdef CONE_START
  tNear = max(tNear, texelFetch(coneStart, min(px, ivec2(frame.resolution.xy) - 1) / CONE_TILE, 0).r);
#endif
  float tFar = frame.march.z * rayLength;
  // The mesh depth bounds the march: nothing behind it can show (and the depth test composites).
  float raster = texelFetch(rasterDepth, min(px, ivec2(frame.resolution.xy) - 1), 0).r;
  if (raster > 0.0 && frame.options.x > 0.5) tFar = min(tFar, linearDepth(raster) * rayLength);
  tFar = sceneRayEnd(origin, dir, tFar);
  float epsPerMetre = frame.march.y * frame.march.w;  // the pixel footprint's (normals)
  Hit h = march(origin, dir, tNear, tFar, int(frame.march.x), frame.tracer.x, frame.tracer.y, frame.tracer.z);

  // Through the same projection as the meshes (a hit at the far plane rounds to depth 0: a miss).
  vec4 clip = frame.viewProjRel * vec4(dir * h.t, 1.0);
  float depth = clip.z / clip.w;
#ifdef SAMPLED_PIXELS
  if (px.x >= int(frame.resolution.x) || px.y >= int(frame.resolution.y)) h.hit = false;
  if (raster > 0.0 && !(h.hit && depth >= raster)) {  // the depth test's answer: the mesh
    outAlbedo = texelFetch(meshAlbedo, px, 0);
    outNormal = texelFetch(meshNormal, px, 0);
    outEmissive = texelFetch(meshEmissive, px, 0);
    outAux = texelFetch(meshAux, px, 0);
    gl_FragDepth = raster;
    return;
  }
#endif
  if (!h.hit || !(depth > 0.0)) {  // depth 0 fails the test where a mesh is: the mesh's G-buffer stays
    outAlbedo = vec4(0.0);
    outNormal = vec4(0.0);
    outEmissive = vec4(0.0);
    outAux = vec4(LAYER_SKY, float(h.steps), float(sdfEvals), -1.0);
    gl_FragDepth = 0.0;  // reversed Z: the far plane
    return;
  }
  vec3 p = origin + dir * h.t;
  vec3 n = sdfNormal(origin + dir * h.tStop, max(0.5 * epsPerMetre * h.t, 1e-5));
  vec3 s = mapSurface(p);  // (its material, and its top-level node for per-object motion)
  int m = int(s.y);
  vec4 colorMetallic = MATERIAL(2 * m);
  vec4 emissiveRoughness = MATERIAL(2 * m + 1);
  outAlbedo = colorMetallic;
  outNormal = vec4(n, emissiveRoughness.w);
  outEmissive = vec4(emissiveRoughness.rgb, 1.0 - float(h.steps) / frame.march.x);
  outAux = vec4(LAYER_SDF, float(h.steps), float(sdfEvals), s.z);
  gl_FragDepth = depth;
}
