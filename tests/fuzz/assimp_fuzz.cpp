// libFuzzer target: FBX / Collada / DirectX import through Assimp, from
// memory. The first byte picks the format hint (Assimp also sniffs the
// content), the rest is the file; the corpus holds Collada XML (the format
// whose reader is most reachable by small mutations), binary FBX and
// DirectX text.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/io/assimp/assimp_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* const kNames[] = {"fuzz.dae", "fuzz.fbx", "fuzz.x", "fuzz.smd"};
  const std::string name = kNames[data[0] % 4];
  kinevo::core::AssimpImportOptions options;
  options.max_values = 1 << 20;
  options.max_joints = 256;
  options.max_duration = 600.0;
  auto r = kinevo::core::ImportAssimpFromMemory(
      std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1), name, options);
  (void)r.ok();
  return 0;
}
