// The edits of secondary motion, each one undo step: adding a spring tail
// (new joints on a character and a chain in the "secondary" document),
// changing the document, baking the chains into a clip, and a ragdoll fall
// from a time of a clip. Each Make* function reads the project as it is and
// returns the command to execute now, or the reason it cannot be made
// (naming the document's JSON path, the chain or the clip).
#pragma once

#include <memory>
#include <string>

#include <glm/glm.hpp>

#include "core/base/status.h"
#include "core/command/command.h"
#include "core/project/project.h"
#include "core/secondary/secondary_doc.h"

namespace kinevo::core::secondary {

// The project's document (an empty one when it has none). `source` names the
// project in errors ("demo.kinevo").
Expected<SecondaryDoc> ProjectSecondary(const Project& project, std::string_view source);

// Sets the document (SetExtensionCommand; the empty document removes it).
// Refuses a document whose chains fail ChainProblem or whose ragdoll fails
// RagdollProblem.
Expected<std::unique_ptr<Command>> MakeSetSecondary(const SecondaryDoc& doc, std::string label);

struct SpringTail {
  int character = 0;          // index into the scene's characters
  std::string parent;         // the joint the tail hangs from
  int links = 6;              // 1..kMaxChainLinks
  float length = 0.6f;        // metres, the whole tail, in [0.01, 10]
  std::string name = "tail";  // joint names "<name>_1".. and the chain's name (made unique)
  // Where the tail points at rest, in model space (normalised; not zero):
  // behind and a little down for a character facing +Z.
  glm::vec3 direction{0.0f, -0.35f, -1.0f};
};
// "Add spring tail": links + 1 new joints under `parent` (the first at the
// parent, each next one length / links further along `direction`; each but
// the tip with X, Y, Z rotation DOFs limited to ±2 rad), and a chain over them
// with default parameters in the document. One undo step.
Expected<std::unique_ptr<Command>> MakeAddSpringTail(const Project& project,
                                                     const SpringTail& tail);

// Bakes every chain of the clip's character, in document order, into the
// clip (BakeChain). Fails when the clip's character has no chain.
Expected<std::unique_ptr<Command>> MakeBakeChains(const Project& project, int clip);

// A ragdoll fall of the clip from `start` seconds with the document's
// ragdoll settings (BakeRagdoll).
Expected<std::unique_ptr<Command>> MakeRagdoll(const Project& project, int clip, float start);

}  // namespace kinevo::core::secondary
