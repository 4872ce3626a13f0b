// libFuzzer target: the glTF importer from memory (.gltf text or .glb). External URIs resolve
// against a folder that does not exist, so only the bytes given are read.
#include <cstddef>
#include <cstdint>

#include "assets/gltf_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  hybrid::importGltfFromMemory(data, size, "fuzz.gltf", "/nonexistent-fuzz-dir");
  return 0;
}
