#version 460
#extension GL_GOOGLE_include_directive : require
// Reflection resolve at the output's pixels (render scale 1): see lib/resolve.glsl.
#include "lib/resolve.glsl"
