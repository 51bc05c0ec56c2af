// libFuzzer target: the evolution session document
// (session/evolution/evolution_document.h, a project's
// extensions["evolution"]). A document that loads must survive the save
// format: written back with EvolutionDocumentToText it loads again and is
// equal (a resumed session continues bit-identically).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "session/evolution/evolution_document.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace session = kinevo::session;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto document = session::EvolutionDocumentFromText(text, "fuzz.kinevo extensions/evolution");
  if (!document.ok()) return 0;
  const std::string again = session::EvolutionDocumentToText(*document);
  auto reloaded = session::EvolutionDocumentFromText(again, "fuzz-resaved");
  if (!reloaded.ok()) {
    std::fprintf(stderr, "a loaded document does not load back: %s\n", reloaded.message().c_str());
    __builtin_trap();
  }
  if (!(*reloaded == *document)) {
    std::fprintf(stderr, "a loaded document changes when saved and loaded again\n");
    __builtin_trap();
  }
  return 0;
}
