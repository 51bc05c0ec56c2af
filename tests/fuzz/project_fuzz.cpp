// libFuzzer target: project files (.kinevo) parsed from memory, as LoadProject
// does after reading the file. A project that loads must also survive the
// save format: written back with ProjectToJson, it loads again and is equal
// (what SaveProject's "refuse what could not be loaded back" relies on).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "core/project/project_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view json(reinterpret_cast<const char*>(data), size);
  auto project = kinevo::core::ProjectFromJson(json, "fuzz.kinevo");
  if (!project.ok()) return 0;
  const std::string again = kinevo::core::ProjectToJson(*project);
  auto reloaded = kinevo::core::ProjectFromJson(again, "fuzz-resaved.kinevo");
  if (!reloaded.ok()) {
    std::fprintf(stderr, "a loaded project does not load back: %s\n",
                 reloaded.status().message().c_str());
    __builtin_trap();
  }
  if (!(*reloaded == *project)) {
    std::fprintf(stderr, "a loaded project changes when saved and loaded again\n");
    __builtin_trap();
  }
  return 0;
}
