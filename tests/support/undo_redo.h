#pragma once

// The check every undoable session command needs: after the command ran,
// undo gives back exactly the project before it, and redo exactly the
// project after it.

#include <gtest/gtest.h>

#include "core/command/command.h"
#include "core/project/project.h"

namespace kinevo::testing {

// `project` is the state after the command `undo` executed last; `before`
// the state before it. Leaves `project` as after the command.
inline ::testing::AssertionResult UndoAndRedoRestore(core::UndoStack& undo, core::Project& project,
                                                     const core::Project& before) {
  const core::Project after = project;
  if (!undo.Undo(project)) return ::testing::AssertionFailure() << "nothing to undo";
  if (!(project == before))
    return ::testing::AssertionFailure() << "undo did not restore the project";
  if (!undo.Redo(project)) return ::testing::AssertionFailure() << "nothing to redo";
  if (!(project == after))
    return ::testing::AssertionFailure() << "redo did not restore the project";
  return ::testing::AssertionSuccess();
}

}  // namespace kinevo::testing
