// Rules driving an existing character's joints: the bake of a RuleBinding of
// the "rules" document (rules_document.h) to keys on one DOF channel of a
// clip. The caller (ui/edit/rules_edits.h) makes it one undo step.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/base/status.h"
#include "core/curve/curve.h"
#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"
#include "core/rules/rules_document.h"

namespace kinevo::core::rules {

// A binding's signal, one value per generation, `seconds` apart.
struct RuleSeries {
  std::vector<float> values;
  float seconds = 0.0f;
};

// The signal of `binding` over the document's systems: Life run from its
// current board for life.generations generations, or the L-system expanded
// 0..iterations times. Fails when a cell lies outside the board, or with the
// L-system's own message (a blow-up, an unmatched bracket).
Expected<RuleSeries> BindingSeries(const RulesDocument& doc, const RuleBinding& binding);

// What baking binding `index` writes: the channel's target
// (the DOF's name) and its new curve, one key per generation
// (offset + scale * value, clamped to the DOF's limits; constant keys for a
// cell's on / off, linear otherwise), and the clip duration that covers them
// (the clip's own when it is longer).
struct BindingBake {
  std::string target;
  Curve curve;
  float duration = 0.0f;
};

// `clip` is the project's clip the binding names (null when it has none),
// `skeleton` that clip's character's (null when it has none): core/rules
// sees no project. Refuses, naming `source` and the binding's JSON path, a
// binding whose clip is missing or has no character, or whose DOF that
// character lacks: "demo.kinevo /extensions/rules/bindings/0/dof: character
// 'hero' has no DOF 'l_elbw.rz'".
Expected<BindingBake> BakeBinding(const RulesDocument& doc, int index, const Clip* clip,
                                  const Skeleton* skeleton, std::string_view source);

}  // namespace kinevo::core::rules
