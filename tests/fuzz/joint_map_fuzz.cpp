// libFuzzer target: retargeting joint maps (core/io/retarget, the
// {"target joint": "source joint"} files `kinevo-cli import --map` and
// datasets read).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/io/retarget/retarget.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto map = kinevo::core::ParseJointMap(
      std::string_view(reinterpret_cast<const char*>(data), size), "fuzz_map.json");
  (void)map.ok();
  return 0;
}
