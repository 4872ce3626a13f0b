// Sphere tracing (Hart 1996) with a pixel-footprint hit epsilon, plus the secondary rays.
// Needs map() from the generated scene code.
#ifndef HYBRID_MARCH_GLSL
#define HYBRID_MARCH_GLSL

const int HIT_REFINE_STEPS = 3;

struct Hit {
  bool hit;
  float t;
  int steps;
};

// March from tStart to tEnd; a hit when the distance drops below epsPerMetre * t (the cone of the
// pixel's footprint), so far surfaces stop no sooner than a pixel can resolve.
Hit march(vec3 origin, vec3 dir, float tStart, float tEnd, int maxSteps, float epsPerMetre, float epsMin) {
  Hit h = Hit(false, tStart, 0);
  float t = tStart;
  for (int i = 0; i < maxSteps; ++i) {
    if (t > tEnd) break;
    float d = map(origin + dir * t);
    h.steps = i + 1;
    if (d < max(epsPerMetre * t, epsMin)) {
      // Refine: the stop can be up to an epsilon short of the surface (a pixel footprint, far more
      // than depth precision needs); a few more steps, which may go back, close the gap. Forward
      // they go at most one epsilon, so a fractal keeps the level of detail the footprint gave it.
      float limit = t + max(epsPerMetre * t, epsMin);
      for (int j = 0; j < HIT_REFINE_STEPS; ++j) t = min(t + map(origin + dir * t), limit);
      h.hit = true;
      h.t = t;
      return h;
    }
    t += d;
  }
  h.t = t;
  return h;
}

// Normal from the tetrahedral difference (four map() calls instead of six).
vec3 sdfNormal(vec3 p, float h) {
  const vec2 k = vec2(1.0, -1.0);
  return normalize(k.xyy * map(p + k.xyy * h) + k.yyx * map(p + k.yyx * h) + k.yxy * map(p + k.yxy * h) +
                   k.xxx * map(p + k.xxx * h));
}

// Soft shadow with Quilez's improved penumbra (2018): estimates the closest approach between
// successive spheres, so the penumbra has no banding from the step pattern. `k` sets the sharpness
// (the light's size lowers it). Distances no nearer than the shaded point's own tangent plane
// (offset + t n.l) are the receiver itself, whose falloff n.l already gives: they do not darken, so
// a surface never self-shadows in terraces at grazing light, nor where the light nears a surface.
float softShadow(vec3 origin, vec3 n, float offset, vec3 dir, float tMin, float tMax, float k, int maxSteps) {
  float res = 1.0;
  float t = tMin;
  float prev = 1e20;
  float nl = dot(n, dir);
  for (int i = 0; i < maxSteps && t < tMax; ++i) {
    float d = map(origin + dir * t);
    if (d < 1e-5 * max(1.0, t)) return 0.0;
    float y = d * d / (2.0 * prev);
    float dd = sqrt(max(d * d - y * y, 0.0));
    if (d < 0.9 * (offset + t * nl)) res = min(res, k * dd / max(t - y, 1e-6));
    prev = d;
    t += d;
  }
  // The light itself: where the march ends varies from pixel to pixel with its step pattern, so the
  // penumbra of what lies near the light is taken at the light, not at the last sample.
  if (t >= tMax && tMax < 1e6) {
    float d = map(origin + dir * tMax);
    if (d < 0.9 * (offset + tMax * nl)) res = min(res, k * d / tMax);
  }
  res = clamp(res, 0.0, 1.0);
  return res * res * (3.0 - 2.0 * res);
}

// Ambient occlusion marched along the normal (Evans 2006 / Quilez): samples at growing distances,
// each weighted by how much nearer the scene is than the sample point.
float normalAO(vec3 p, vec3 n, int samples, float reach) {
  float occlusion = 0.0;
  float weight = 1.0;
  float total = 0.0;
  for (int i = 1; i <= samples; ++i) {
    float h = reach * float(i) / float(samples);
    float d = map(p + n * h);
    occlusion += weight * clamp(h - d, 0.0, h) / h;
    total += weight;
    weight *= 0.7;
  }
  return clamp(1.0 - occlusion / total, 0.0, 1.0);
}
#endif
