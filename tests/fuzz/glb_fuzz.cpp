// libFuzzer target: GLB import from memory. Inputs that do not start with the
// GLB magic get it prepended (with a matching length), so the fuzzer spends
// its time inside the container and chunk parsing.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/io/gltf/gltf_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() < 4 || bytes.compare(0, 4, "glTF") != 0) {
    std::string glb = "glTF";
    const uint32_t version = 2;
    const uint32_t total = static_cast<uint32_t>(12 + bytes.size());
    glb.append(reinterpret_cast<const char*>(&version), 4);
    glb.append(reinterpret_cast<const char*>(&total), 4);
    bytes = glb + bytes;
  }
  kinevo::core::GltfImportOptions options;
  options.limits.max_buffer_bytes = size_t{1} << 20;
  options.limits.max_accessor_elements = size_t{1} << 16;
  options.limits.max_samples = size_t{1} << 18;
  auto r = kinevo::core::ImportGltfFromMemory(bytes, "fuzz.glb", options);
  (void)r.ok();
  return 0;
}
