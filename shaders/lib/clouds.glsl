// The clouds' march (lib for clouds*.comp.glsl): a volume's records, its density lookup with empty
// cells skipped, the light march or the light map, the phase and the integration of one ray. Needs
// `frame`, and `CLOUD_LIGHT_MAP` (a constant: the light maps are built and read, not a march per sample).
#ifndef HYBRID_CLOUDS_GLSL
#define HYBRID_CLOUDS_GLSL
layout(set = 0, binding = BINDING_CLOUD_RECORDS) uniform samplerBuffer cloudRecords;
layout(set = 0, binding = BINDING_CLOUD_CELLS) uniform samplerBuffer cloudCells;
layout(set = 0, binding = BINDING_CLOUD_BRICKS) uniform samplerBuffer cloudBricks;
layout(set = 0, binding = BINDING_CLOUD_LIGHT_MAP) uniform samplerBuffer cloudLightMap;

const float CLOUD_PI = 3.14159265;

struct Cloud {
  vec4 row0, row1, row2;  // index-from-world (world relative to the render origin)
  vec4 cells;             // dims, first cell
  vec4 origin;            // first voxel of cell 0, steps of a ray across its chord of the box (clouds.steps)
  vec4 medium;            // extinction per metre per unit value, albedo, phase g, 0
  vec4 lattice;           // the light maps' points per axis, their spacing (index units) from the box's low corner
  vec4 lightMaps;         // the first sun's map's first texel, texels per map (sun k's: first + k x texels);
                          // z: clouds.layout nanovdb, its NanoVDB grid's first word (the float's bits)
};
Cloud cloud(int i) {
  int b = CLOUD_RECORD_TEXELS * i;
  return Cloud(texelFetch(cloudRecords, b), texelFetch(cloudRecords, b + 1), texelFetch(cloudRecords, b + 2),
               texelFetch(cloudRecords, b + 3), texelFetch(cloudRecords, b + 4), texelFetch(cloudRecords, b + 5),
               texelFetch(cloudRecords, b + 6), texelFetch(cloudRecords, b + 7));
}
vec3 toIndex(Cloud c, vec3 p) {
  vec4 p4 = vec4(p, 1.0);
  return vec3(dot(c.row0, p4), dot(c.row1, p4), dot(c.row2, p4));
}
vec3 toIndexDir(Cloud c, vec3 d) { return vec3(dot(c.row0.xyz, d), dot(c.row1.xyz, d), dot(c.row2.xyz, d)); }

// The grid's value at index point q, trilinear in a brick (two fetches); x: the value, y: in an
// empty cell, how far (index units) a ray along unit index direction u goes before a brick can
// begin: to the cell's exit, then the cell's gap to the nearest brick; in an empty octant of a
// brick (4^3 voxels whose samples read only zeros: the cell's y holds the brick's mask of them,
// brickEmptyOctants), to the octant's exit; 0 where the value can be other than 0.
// Two counts (the bench's cloud_reads_per_pixel and cloud_voxel_reads_per_pixel): every lookup,
// and those that read the grid's values (its voxels, or a light map's lattice: mappedIntegral).
// The sparse march reads voxels only where they can be other than 0 (elsewhere its two fetches go
// to the first texel, the same for every lane, and are not used: on llvmpipe a branch around them
// costs more than such a fetch); the dense march (clouds.skip_empty off, the baseline) reads at
// every step, as a march through a dense grid of the box would.
int cloudReads = 0, cloudVoxelReads = 0;
vec2 cloudSample(Cloud c, vec3 q, vec3 u) {
  ++cloudReads;
  vec3 rel = q + 0.5 - c.origin.xyz;
  vec3 cell = clamp(floor(rel / 8.0), vec3(0.0), c.cells.xyz - 1.0);
  ivec3 ci = ivec3(cell), dims = ivec3(c.cells.xyz);
  vec2 entry = texelFetch(cloudCells, int(c.cells.w) + ci.x + dims.x * (ci.y + dims.y * ci.z)).xy;
  vec3 inCell = q - (c.origin.xyz + cell * 8.0);  // voxels from the cell's first voxel centre
  vec3 octant = vec3(greaterThanEqual(inCell, vec3(3.5)));
  bool brick = entry.x >= 0.0;
  bool emptyOctant = ((int(entry.y) >> int(dot(octant, vec3(1.0, 2.0, 4.0)))) & 1) != 0;
  bool read = (brick && !emptyOctant) || frame.clouds.w != 0.0;
  cloudVoxelReads += read ? 1 : 0;
  const int S = MESH_BRICK_STORED;
  vec3 f = clamp(inCell + 1.0, vec3(0.0), vec3(float(S) - 1.001));
  ivec3 i0 = ivec3(f);
  vec3 t = f - vec3(i0);
  int at = read ? max(int(entry.x), 0) * S * S * S + (i0.z * S + i0.y) * S + i0.x : 0;
  vec4 z0 = texelFetch(cloudBricks, at), z1 = texelFetch(cloudBricks, at + S * S);
  vec4 alongX = mix(vec4(z0.xz, z1.xz), vec4(z0.yw, z1.yw), t.x);
  vec2 alongY = mix(alongX.xz, alongX.yw, t.y);
  float value = mix(alongY.x, alongY.y, t.z);
  // The box the ray leaves: the cell's, or in a brick the octant's.
  vec3 lo = brick ? octant * 4.0 - 0.5 : vec3(-0.5);
  vec3 toExit = (mix(lo, lo + (brick ? 4.0 : 8.0), greaterThan(u, vec3(0.0))) - inCell) /
                mix(u, vec3(1e-20), lessThan(abs(u), vec3(1e-20)));
  float leave = max(min(toExit.x, min(toExit.y, toExit.z)), 0.0);
  return brick ? (emptyOctant ? vec2(0.0, leave + 1e-3) : vec2(value, 0.0)) : vec2(0.0, leave + entry.y + 1e-3);
}

// The density lookup of the clouds' march: the bricks', or with CLOUD_NANOVDB_LIB (the static
// cloud shaders' second build, which includes lib/cloud_nanovdb.glsl after this file) NanoVDB's
// (clouds.layout). (Two builds, not a constant: PNanoVDB's code, even unused, takes llvmpipe seconds
// to compile.)
#ifdef CLOUD_NANOVDB_LIB
vec2 nanoSample(Cloud c, vec3 q, vec3 u);
#define CLOUD_DENSITY(c, q, u) nanoSample(c, q, u)
#else
#define CLOUD_DENSITY(c, q, u) cloudSample(c, q, u)
#endif

// Where a ray (index point q, index direction u) is inside the cloud's box: (entry, exit) in units of u.
vec2 indexSegment(Cloud c, vec3 q, vec3 u) {
  vec3 inv = 1.0 / mix(u, vec3(1e-20), lessThan(abs(u), vec3(1e-20)));
  vec3 lo = c.origin.xyz - 0.5, hi = lo + c.cells.xyz * 8.0;
  vec3 a = (lo - q) * inv, b = (hi - q) * inv;
  vec3 near = min(a, b), far = max(a, b);
  return vec2(max(max(near.x, near.y), near.z), min(min(far.x, far.y), far.z));
}
// Where a ray (world, unit direction) is inside the cloud's box: (entry, exit) in metres.
vec2 cloudSegment(Cloud c, vec3 o, vec3 d) { return indexSegment(c, toIndex(c, o), toIndexDir(c, d)); }

float henyeyGreenstein(float cosTheta, float g) {
  float denom = 1.0 + g * g - 2.0 * g * cosTheta;
  return (1.0 - g * g) / (4.0 * CLOUD_PI * denom * sqrt(denom));
}
// A forward lobe (g) and a weaker backward one: clouds' silver lining and their glow seen from the sun's side.
float cloudPhase(float cosTheta, float g) { return mix(henyeyGreenstein(cosTheta, g), henyeyGreenstein(cosTheta, -0.5 * g), 0.2); }

// The grid's integral (value x metres) from index point q along uPerMetre (a world direction's
// index image: index units per metre) to the box's exit, in `steps` steps (none: 0; on llvmpipe a
// loop whose lanes all have no steps left costs one turn, where a branch would cost every turn).
// With `skip`, empty cells are crossed at once (the midpoint rule: a step whose midpoint is empty
// adds nothing). Times the medium's density, the optical depth: the cloud's own shadow.
float indexOpticalDepth(Cloud c, vec3 q, vec3 uPerMetre, int steps, bool skip) {
  vec2 seg = indexSegment(c, q, uPerMetre);
  float start = max(seg.x, 0.0), end = max(seg.y, start), dt = (end - start) / float(max(steps, 1)), integral = 0.0;
  float indexPerMetre = length(uPerMetre);
  vec3 u = uPerMetre / indexPerMetre;
  float t = start;
  for (int i = 0; i < steps && t < end; ++i) {
    float step = min(dt, end - t), at = t + 0.5 * step;
    vec2 s = CLOUD_DENSITY(c, q + uPerMetre * at, u);
    integral += s.x * step;
    t = s.y > 0.0 && skip ? max(at + s.y / indexPerMetre, t + step) : t + step;
    if (i + 1 >= steps || t >= end) break;  // (the loop's test, a turn early: lib/march.glsl)
  }
  return integral;
}

// The same integral toward sun k from its light map (render/cloud_volumes.h), at index point q
// clamped into the box: trilinear between the lattice's points, two fetches of neighbour texels.
float mappedIntegral(Cloud c, vec3 q, int k) {
  ++cloudReads, ++cloudVoxelReads;
  vec3 f = clamp((q - (c.origin.xyz - 0.5)) / c.lattice.w, vec3(0.0), c.lattice.xyz - 1.001);
  ivec3 i0 = ivec3(f), n = ivec3(c.lattice.xyz);
  vec3 t = f - vec3(i0);
  int at = int(c.lightMaps.x + c.lightMaps.y * float(k)) + i0.x + n.x * (i0.y + n.y * i0.z);
  vec4 z0 = texelFetch(cloudLightMap, at), z1 = texelFetch(cloudLightMap, at + n.x * n.y);
  vec4 alongX = mix(vec4(z0.xz, z1.xz), vec4(z0.yw, z1.yw), t.x);
  vec2 alongY = mix(alongX.xz, alongX.yw, t.y);
  return mix(alongY.x, alongY.y, t.z);
}

// Optical depth from p toward sun k (unit direction l) through cloud c: from the light map at the
// point where the light ray meets the box (p, inside it), or a march of `steps`.
float sunOpticalDepth(Cloud c, vec3 p, vec3 l, int k, int steps) {
  vec3 q = toIndex(c, p), u = toIndexDir(c, l);
  if (CLOUD_LIGHT_MAP) {
    vec2 seg = indexSegment(c, q, u);
    return seg.y > max(seg.x, 0.0) ? c.medium.x * mappedIntegral(c, q + u * max(seg.x, 0.0), k) : 0.0;
  }
  return c.medium.x * indexOpticalDepth(c, q, u, steps, frame.clouds.w == 0.0);
}

// Single scattering plus Wrenninge et al.'s (2013) approximation of the multiple scattering that
// makes clouds white: octave i scatters a^i as much, through b^i of the optical depth, with c^i of
// the anisotropy (a = b = c = 1/2, three octaves). The phases are the ray's, once per light:
// (a^i phase(g c^i)) for i = 0, 1, 2.
vec3 octavePhases(float cosTheta, float g) {
  return vec3(cloudPhase(cosTheta, g), 0.5 * cloudPhase(cosTheta, 0.5 * g), 0.25 * cloudPhase(cosTheta, 0.25 * g));
}
float scatteredFraction(vec3 phases, float opticalDepth) {
  float e1 = exp(-0.25 * opticalDepth), e2 = e1 * e1;  // (exp(-od b^i), b = 1/2: one exp)
  return dot(phases, vec3(e2 * e2, e2, e1));
}

// What reaches p from sun k (toward l) through every cloud: exp of the optical depth along the
// light ray, from the light maps or in `steps` steps over each box it crosses (the lighting pass's
// shadow rays take it: surfaces under clouds are shadowed by them).
float cloudsTransmittance(vec3 p, vec3 l, int k, int volumes, int steps) {
  float optical = 0.0;
  for (int v = 0; v < volumes; ++v) optical += sunOpticalDepth(cloud(v), p, l, k, steps);
  return exp(-optical);
}

// The clouds' sky map's directions (frame.cloudSky: the clouds' bounds seen from the camera):
// uv in [0, 1]^2 over azimuth (about -z toward +x) and elevation; outside it, no cloud.
const float CLOUD_TWO_PI = 6.28318531;
vec2 cloudSkyUv(vec3 d) {
  float azimuth = atan(d.x, -d.z) - frame.cloudSky.x;
  azimuth -= CLOUD_TWO_PI * floor(azimuth / CLOUD_TWO_PI + 0.5);  // (to -pi .. pi about the centre)
  float elevation = asin(clamp(d.y, -1.0, 1.0));
  return vec2(0.5 + 0.5 * azimuth / frame.cloudSky.y, (elevation - frame.cloudSky.z) / (frame.cloudSky.w - frame.cloudSky.z));
}
vec3 cloudSkyDirection(vec2 uv) {
  float azimuth = frame.cloudSky.x + (2.0 * uv.x - 1.0) * frame.cloudSky.y;
  float elevation = mix(frame.cloudSky.z, frame.cloudSky.w, uv.y);
  return vec3(sin(azimuth) * cos(elevation), sin(elevation), -cos(azimuth) * cos(elevation));
}

struct CloudLight {
  vec3 inscattered;  // radiance scattered toward the eye
  float transmittance;
};

// Cloud c along the ray from eye (unit direction dir) up to tScene, each step sampled at `offset`
// of its length: single scattering toward each directional light with a light march per sample
// (self-shadowed), the octaves of multiple scattering, the sky's ambient light, each step
// integrated energy-conservingly (Hillaire 2015): S (1 - exp(-sigma dt)) / sigma, not S dt.
CloudLight marchCloud(Cloud c, vec3 eye, vec3 dir, float tScene, float offset) {
  CloudLight r = CloudLight(vec3(0.0), 1.0);
  vec2 seg = cloudSegment(c, eye, dir);
  float t0 = max(seg.x, 0.0), t1 = min(seg.y, tScene);
  vec3 u = toIndexDir(c, dir);
  float indexPerMetre = length(u);
  u /= indexPerMetre;
  // The ray's own chord in clouds.steps steps: a short chord (the box's edge, a surface inside the
  // cloud) is sampled as finely as the long ones, not at the box diagonal's step.
  float dt = max(t1 - t0, 0.0) / c.origin.w;  // (metres)
  float sigmaScale = c.medium.x, albedo = c.medium.y, g = c.medium.z;
  // Each directional light's direction and its octaves' phases for this ray (constant along it).
  int count = min(int(frame.skyGround.w), MAX_LIGHTS);
  vec3 toLight[MAX_LIGHTS], phases[MAX_LIGHTS], radiance[MAX_LIGHTS];
  int suns = 0;
  for (int k = 0; k < count; ++k) {
    GpuLight gl = frame.lights[k];
    if (gl.positionOrDirection.w != LIGHT_DIRECTIONAL) continue;
    toLight[suns] = -normalize(gl.positionOrDirection.xyz);
    phases[suns] = octavePhases(dot(dir, toLight[suns]), g);
    radiance[suns++] = albedo * gl.colorRadius.rgb;
  }
  // Steps of dt from t0 (the last one cut at t1), each sampled at its offset point (the midpoint
  // rule); a sample in an empty cell (density 0 there) moves on from it at once to where a brick
  // may begin. One lookup a turn: every pixel's ray takes at least one turn per volume. The ray
  // stops where what it sees through is below clouds.min_transmittance: what lies behind could
  // change its light by no more than that fraction.
  float t = t0;
  for (int i = 0; i < 4096 && t < t1 && r.transmittance > frame.clouds.y; ++i) {
    float step = min(dt, t1 - t);
    float at = t + offset * step;
    vec3 p = eye + dir * at;
    vec2 s = CLOUD_DENSITY(c, toIndex(c, p), u);
    if (s.y > 0.0 && frame.clouds.w == 0.0) {
      t = max(at + s.y / indexPerMetre, t + step);
      if (t >= t1) break;
      continue;
    }
    float sigma = sigmaScale * s.x;
    // (Where the density is 0 the step scatters nothing: no light march, no light map read.)
    int marchToLight = sigma > 0.0 ? int(frame.clouds.z) : 0, litSuns = sigma > 0.0 ? suns : 0;
    vec3 light = albedo * frame.cloudAmbient.rgb;  // the sky, scattered isotropically
    for (int k = 0; k < litSuns; ++k) {
      light += radiance[k] * scatteredFraction(phases[k], sunOpticalDepth(c, p, toLight[k], k, marchToLight));
      if (k + 1 >= litSuns) break;  // (the loop's test, a turn early: lib/march.glsl)
    }
    float stepT = exp(-sigma * step);
    r.inscattered += r.transmittance * light * (1.0 - stepT);  // (sigma_s L (1 - T) / sigma_t, albedo in L)
    r.transmittance *= stepT;
    t += step;
    if (t >= t1 || r.transmittance <= frame.clouds.y) break;  // (the loop's test, a turn early: lib/march.glsl)
  }
  return r;
}

// Every cloud along the ray up to tScene, front to back: the volumes whose boxes it crosses, each
// in the order the ray enters it (ties by index), so that overlapping volumes composite as the ray
// meets them; the others cost a box test a turn. (No array of entries: on llvmpipe a dynamically
// indexed local array is scattered to memory per lane, slower than testing the boxes again.)
CloudLight marchClouds(vec3 eye, vec3 dir, float tScene, float offset) {
  int volumes = min(int(frame.clouds.x), MAX_CLOUD_VOLUMES);
  CloudLight sum = CloudLight(vec3(0.0), 1.0);
  float lastEntry = -1.0;
  int last = -1;
  for (int n = 0; n < volumes; ++n) {
    int next = -1;
    float best = 3.4e38;
    for (int v = 0; v < volumes; ++v) {
      vec2 seg = cloudSegment(cloud(v), eye, dir);
      float entry = max(seg.x, 0.0);
      bool crossed = seg.y > entry && entry < tScene, after = entry > lastEntry || (entry == lastEntry && v > last);
      if (crossed && after && entry < best) best = entry, next = v;
      if (v + 1 >= volumes) break;  // (the loop's test, a turn early: lib/march.glsl)
    }
    if (next < 0) break;
    CloudLight r = marchCloud(cloud(next), eye, dir, tScene, offset);
    sum.inscattered += sum.transmittance * r.inscattered;
    sum.transmittance *= r.transmittance;
    lastEntry = best, last = next;
    if (n + 1 >= volumes) break;
  }
  return sum;
}

// Where the ray meets the clouds' boxes: the nearest entry and the farthest exit (metres), and
// whether it meets any.
vec3 cloudsSpan(vec3 eye, vec3 dir) {
  vec3 span = vec3(3.4e38, 0.0, 0.0);
  for (int v = 0; v < int(frame.clouds.x); ++v) {
    vec2 seg = cloudSegment(cloud(v), eye, dir);
    bool crossed = seg.y > max(seg.x, 0.0);
    span = crossed ? vec3(min(span.x, max(seg.x, 0.0)), max(span.y, seg.y), 1.0) : span;
    if (v + 1 >= int(frame.clouds.x)) break;  // (the loop's test, a turn early: lib/march.glsl)
  }
  return span;
}
#endif
