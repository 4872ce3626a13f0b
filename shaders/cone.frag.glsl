// Cone prepass (cone marching; the conservative bound of Keinert et al. 2014's section on it): one
// ray per tile of CONE_TILE x CONE_TILE output pixels, marched against a distance lowered by how
// far the tile's pixel rays can be from it, so that the distance it reaches is free of surfaces
// for every one of them: their march starts there. The scene header is prepended at run time.
#include "lib/camera.glsl"
#include "lib/march.glsl"

layout(location = 0) out float outStart;

void main() {
  vec2 tile = floor(gl_FragCoord.xy);
  vec2 first = tile * float(CONE_TILE), last = min(first + float(CONE_TILE - 1), frame.resolution.xy - 1.0);
  vec3 dir = normalize(pixelRay(0.5 * (first + last)));
  // The widest angle between this ray and a pixel ray of the tile: at a corner pixel's centre.
  float cosBeta = 1.0;
  for (int i = 0; i < 4; ++i) {
    vec2 corner = vec2((i & 1) != 0 ? last.x : first.x, (i & 2) != 0 ? last.y : first.y);
    cosBeta = min(cosBeta, dot(dir, normalize(pixelRay(corner))));
  }
  // Unit rays within angle beta of `dir` are within 2 t sin(beta / 2) of its point at t.
  float spread = 2.0 * sqrt(max(0.5 * (1.0 - cosBeta), 0.0)) * 1.001;
  vec3 origin = frame.cameraPosition.xyz;
  float t = frame.cameraUp.w;  // the near plane along the centre ray: no pixel ray starts nearer
  // (Stopped where the scene ends along its centre ray: what it reached is free for every pixel ray
  // all the same, and one that starts past its own end misses at once.)
  float tFar = sceneRayEnd(origin, dir, frame.march.z);
  for (int i = 0; i < int(frame.march.x) && t < tFar; ++i) {
    float d = map(origin + dir * t) - t * spread;
    if (d < 0.01 * t * spread + 1e-5) break;  // the cone touches a surface (or the camera is inside one)
    t += d;
    if (t >= tFar || i + 1 >= int(frame.march.x)) break;  // (the loop's test, a turn early: lib/march.glsl)
  }
  outStart = t;
}
