// libFuzzer target: BVH import from memory.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/io/bvh/bvh_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  kinevo::core::BvhImportOptions options;
  options.max_values = 1 << 20;
  auto r = kinevo::core::ImportBvhFromText(
      std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.bvh", options);
  (void)r.ok();
  return 0;
}
