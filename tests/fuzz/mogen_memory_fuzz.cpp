// libFuzzer target: MoGen memory files (learn/mogen/memory_file.h). A memory
// that loads must survive the save format: written back with MemoryToJson it
// loads again and writes the same text (the file promises that a generator
// continues bit for bit after a save and a load).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "learn/mogen/memory_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace mogen = kinevo::learn::mogen;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto generator = mogen::MemoryFromJson(text, "fuzz_memory.json");
  if (!generator.ok()) return 0;
  const std::string again = mogen::MemoryToJson(**generator);
  auto reloaded = mogen::MemoryFromJson(again, "fuzz_memory-resaved.json");
  if (!reloaded.ok()) {
    std::fprintf(stderr, "a loaded memory does not load back: %s\n", reloaded.message().c_str());
    __builtin_trap();
  }
  if (mogen::MemoryToJson(**reloaded) != again) {
    std::fprintf(stderr, "a loaded memory changes when saved and loaded again\n");
    __builtin_trap();
  }
  return 0;
}
