// libFuzzer target: the evolve config of `kinevo-cli evolve --config FILE`
// (session/evolution/evolve_setup.h), read against the demo project, which
// has the characters, clips, props and DOFs a config names. A config either
// is refused with a message or gives a setup that EvolutionSession accepts;
// reading it never crashes, hangs or allocates without bound.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/project/project_io.h"
#include "session/evolution/evolution_session.h"
#include "session/evolution/evolve_setup.h"

namespace {

const kinevo::core::Project& Demo() {
  static const kinevo::core::Project project = [] {
    auto loaded = kinevo::core::LoadProject(std::string(KINEVO_FUZZ_DATA_DIR) +
                                            "/../../../assets/demo/demo.kinevo");
    if (!loaded.ok()) {
      std::fprintf(stderr, "evolve_config_fuzz: %s\n", loaded.message().c_str());
      __builtin_trap();
    }
    return std::move(loaded).value();
  }();
  return project;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const nlohmann::json config =
      nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (config.is_discarded()) return 0;
  auto setup = kinevo::session::MakeEvolveSetup(Demo(), config, "fuzz.json");
  if (!setup.ok()) return 0;
  // What the reader accepts, a session must accept: the CLI starts it next.
  kinevo::session::EvolutionSession session(std::move(setup).value());
  if (kinevo::core::Status valid = session.Validate(); !valid.ok()) {
    std::fprintf(stderr, "an accepted config makes a session that is not valid: %s\n",
                 valid.message().c_str());
    __builtin_trap();
  }
  return 0;
}
