// libFuzzer target: the editor's preferences file (ui/preferences.h). Reading
// is forgiving (missing fields keep their defaults); preferences that load
// must load again from what PreferencesToJson writes, to the same text.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "ui/preferences.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace ui = kinevo::ui;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto preferences = ui::PreferencesFromJson(text, "preferences.json");
  if (!preferences.ok()) return 0;
  const std::string again = ui::PreferencesToJson(*preferences);
  auto reloaded = ui::PreferencesFromJson(again, "preferences-resaved.json");
  if (!reloaded.ok()) {
    std::fprintf(stderr, "saved preferences do not load back: %s\n", reloaded.message().c_str());
    __builtin_trap();
  }
  if (ui::PreferencesToJson(*reloaded) != again) {
    std::fprintf(stderr, "preferences change when saved and loaded again\n");
    __builtin_trap();
  }
  return 0;
}
