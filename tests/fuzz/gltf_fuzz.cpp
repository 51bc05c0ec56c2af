// libFuzzer target: glTF JSON (.gltf) import from memory. Any input must give
// a result or a Status; ASan/UBSan report anything else.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/io/gltf/gltf_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  kinevo::core::GltfImportOptions options;
  // Small limits keep each run fast and bound memory like a real import.
  options.limits.max_buffer_bytes = size_t{1} << 20;
  options.limits.max_accessor_elements = size_t{1} << 16;
  options.limits.max_samples = size_t{1} << 18;
  auto r = kinevo::core::ImportGltfFromMemory(
      std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.gltf", options);
  (void)r.ok();
  return 0;
}
