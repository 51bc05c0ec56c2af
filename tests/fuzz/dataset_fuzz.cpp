// libFuzzer target: classifier datasets (learn/classifier/dataset.h, the file
// `kinevo-cli train` reads). Examples name project files and captures, which
// the reader loads: they resolve against tests/fuzz/data/, which holds one
// small project (dataset.kinevo). Inputs naming an absolute path or ".." are
// skipped, so a run reads nothing outside that folder.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/base/json_reader.h"
#include "learn/classifier/dataset.h"

#ifndef KINEVO_FUZZ_DATA_DIR
#error "build_fuzzers.sh defines KINEVO_FUZZ_DATA_DIR (tests/fuzz/data)"
#endif

namespace {

// True when some string in `value` (key or value) could name a file outside
// the data folder.
bool NamesOutside(const nlohmann::json& value) {
  const auto outside = [](const std::string& s) {
    return (!s.empty() && (s[0] == '/' || s[0] == '\\')) || s.find("..") != std::string::npos;
  };
  if (value.is_string()) return outside(value.get_ref<const std::string&>());
  if (value.is_object()) {
    for (const auto& [key, item] : value.items()) {
      if (outside(key) || NamesOutside(item)) return true;
    }
  }
  if (value.is_array()) {
    for (const auto& item : value) {
      if (NamesOutside(item)) return true;
    }
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto json = kinevo::core::ParseJson(text, "fuzz.json");
  if (!json.ok() || NamesOutside(*json)) return 0;
  auto dataset = kinevo::learn::DatasetFromJson(*json, "fuzz.json", KINEVO_FUZZ_DATA_DIR);
  if (dataset.ok()) (void)kinevo::learn::DatasetLabels(*dataset);
  return 0;
}
