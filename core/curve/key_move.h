// Moving keys: the one rule by which a set of keys of a curve moves. The undo
// command (core::MoveKeysCommand), the curve editor's drag preview and the
// dope sheet's time transforms (ui/edit/key_edits.h) all call it, so what a
// drag shows before release is, bit for bit, what the command stores.
//
// The rule (as Blender's transform does on release):
//   1. The keys not listed stay exactly where they are.
//   2. Every listed key is changed by the move (its handles travel with it).
//   3. The moved keys are inserted back in their original order (by index),
//      each with Curve::InsertKey, so a moved key landing within 1e-6 s of
//      another key replaces it; where two moved keys meet, the later one
//      (higher original index) wins.
//   4. The curve keeps its extrapolation, and Curve re-sorts the keys and
//      recalculates the handles (auto / auto-clamped neighbours follow, and
//      every handle's time is clamped into its segment).
#pragma once

#include <functional>
#include <span>

#include "core/base/status.h"
#include "core/curve/curve.h"

namespace kinevo::core {

// The curve with keys `indices` (any order, each once, each in
// [0, curve.KeyCount())) shifted by dt seconds and dv stored units, handles
// included. Fails, naming the problem, on an empty list, an index out of
// range, an index listed twice or a non-finite offset.
Expected<Curve> MoveKeys(const Curve& curve, std::span<const int> indices, float dt, float dv);

// The same rule with any change of a key: `move` returns where key `k` goes
// (time, value, handles); it is called once per listed key, in index order,
// and its keys should be finite. Same checks on `indices` as MoveKeys.
Expected<Curve> MoveKeys(const Curve& curve, std::span<const int> indices,
                         const std::function<Key(const Key&)>& move);

}  // namespace kinevo::core
