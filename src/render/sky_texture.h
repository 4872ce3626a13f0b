#pragma once
// The sky cubemap from six images (+x -x +y -y +z -z), sRGB, sampled linearly; a 1x1 stand-in
// when the sky is a gradient, so the lighting pass's descriptor set is always complete.
#include <string>

#include "core/error.h"
#include "gpu/resources.h"
#include "scene/scene.h"

namespace hybrid {

struct SkyTexture {
  Image image;
  VkSampler sampler = VK_NULL_HANDLE;
  std::string key;  // the face paths it holds ("" for the stand-in)
};

// Errors name the scene file, the face's JSON path and the image's problem.
Expected<SkyTexture> loadSkyTexture(Context& ctx, const Scene& scene);
void destroySkyTexture(Context& ctx, SkyTexture& sky);
std::string skyKey(const Sky& sky);

}  // namespace hybrid
