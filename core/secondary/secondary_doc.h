// The "secondary" extension document: the project's spring chains and its
// ragdoll settings, saved with the project (core::Project::extensions) and
// changed only through SetExtensionCommand, so undo, save and recovery cover
// it. Bakes write keys into clips (secondary_commands.h).
//
//   {"chains": [{"name": "tail", "character": "hero",
//                "joints": ["hips", "tail_1", "tail_2"],
//                "stiffness": 20, "damping": 0.4, "gravity": 9.81, "mass": 0.2}],
//    "ragdoll": {"duration": 2.5, "radius": 0.04, "friction": 0.8,
//                "gravity": 9.81, "drag": 0.5, "ground": 0, "iterations": 4}}
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/base/status.h"
#include "core/secondary/ragdoll.h"
#include "core/secondary/spring_chain.h"

namespace kinevo::core::secondary {

inline constexpr const char* kExtensionName = "secondary";
inline constexpr int kMaxChains = 64;

struct SecondaryDoc {
  std::vector<SpringChain> chains;
  RagdollSettings ragdoll;

  int FindChain(std::string_view name) const;
  bool operator==(const SecondaryDoc&) const = default;
};

// Reads the document; errors name `source` and the JSON path
// ("demo.kinevo /extensions/secondary/chains/0/stiffness: stiffness -1 is
// outside [0, 10000]"). Checks counts before allocating, ranges, unique
// non-empty chain names. It does not look at the skeletons (ResolveChain
// does, at bake time).
Expected<SecondaryDoc> ReadSecondary(std::string_view text, std::string_view source);
// Compact canonical JSON (what SetExtensionCommand stores); reading it back
// gives an equal document.
std::string WriteSecondary(const SecondaryDoc& doc);

}  // namespace kinevo::core::secondary
