// Runs a libFuzzer target's LLVMFuzzerTestOneInput on files, outside
// libFuzzer: how the normal test suite (ctest -L fuzz, in the Release and the
// ASan + UBSan trees) replays every input that ever crashed a target
// (tests/fuzz/regressions/<target>/) and the committed corpus
// (tests/fuzz/corpus/<target>/). A reader that crashes, trips a sanitizer or
// breaks a target's own check (__builtin_trap) ends the process, so the test
// fails naming the file it was reading.
//
//   fuzz_replay_<target> DIR_OR_FILE...
//
// Exits 1 when no input was found at all (a test that reads nothing proves
// nothing).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

bool RunFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "%s: cannot read\n", file.string().c_str());
    return false;
  }
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  std::fprintf(stderr, "%s (%zu bytes)\n", file.string().c_str(), bytes.size());
  // A copy of exactly the file's size, so ASan sees a read past its end.
  std::vector<uint8_t> input(bytes.begin(), bytes.end());
  LLVMFuzzerTestOneInput(input.data(), input.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  size_t count = 0;
  bool ok = true;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path arg(argv[i]);
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(arg)) {
      for (const auto& entry : std::filesystem::directory_iterator(arg)) {
        if (entry.is_regular_file() && entry.path().filename().string()[0] != '.') {
          files.push_back(entry.path());
        }
      }
      std::sort(files.begin(), files.end());
    } else if (std::filesystem::exists(arg)) {
      files.push_back(arg);
    }
    for (const auto& file : files) {
      ok = RunFile(file) && ok;
      ++count;
    }
  }
  std::printf("%zu inputs replayed\n", count);
  if (count == 0) {
    std::fprintf(stderr, "no input found in the given folders\n");
    return 1;
  }
  return ok ? 0 : 1;
}
