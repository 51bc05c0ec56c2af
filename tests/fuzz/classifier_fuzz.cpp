// libFuzzer target: motion classifier models (learn/classifier, the file
// `kinevo-cli train` writes and a project keeps as extensions["classifier"]),
// read from text with ClassifierFromText (which reads the MLP with
// MlpFromJson). A model that loads must survive the save format: written back
// with ClassifierText it loads again and is equal.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "learn/classifier/motion_classifier.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto model = kinevo::learn::ClassifierFromText(text, "fuzz.json");
  if (!model.ok()) return 0;
  const std::string again = kinevo::learn::ClassifierText(*model);
  auto reloaded = kinevo::learn::ClassifierFromText(again, "fuzz-resaved.json");
  if (!reloaded.ok()) {
    std::fprintf(stderr, "a loaded model does not load back: %s\n", reloaded.message().c_str());
    __builtin_trap();
  }
  if (!(*reloaded == *model)) {
    std::fprintf(stderr, "a loaded model changes when saved and loaded again\n");
    __builtin_trap();
  }
  return 0;
}
