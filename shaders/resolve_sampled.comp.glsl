#version 460
#extension GL_GOOGLE_include_directive : require
// Reflection resolve on the sampled grid (render scale below 1): see lib/resolve.glsl. Each pixel
// goes out packed for the temporal pass, which then reads one texel per sample.
#define PACKED_SAMPLES
#include "lib/resolve.glsl"
