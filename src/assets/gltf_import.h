#pragma once
// glTF 2.0 import: tinygltf parses, then every reference, bound and value is checked here, since
// tinygltf is a parser, not a validator. Errors name the file and the JSON path of the problem.
#include <cstdint>
#include <string>

#include "assets/model.h"
#include "core/error.h"

namespace hybrid {

Expected<Model> importGltf(const std::string& path);
// From memory (.glb or .gltf text): the fuzzer's entry; external URIs resolve against baseDir.
Expected<Model> importGltfFromMemory(const uint8_t* data, size_t size, const std::string& name,
                                     const std::string& baseDir);

}  // namespace hybrid
