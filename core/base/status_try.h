// KINEVO_TRY: early return of an error Status, for readers that check one
// field after another. Kept beside status.h rather than in it so the many
// files that include status.h do not see the macro.
#pragma once

#include "core/base/status.h"

// Returns the error of `expr` (a core::Status) from the enclosing function,
// which returns a Status or an Expected<T>; goes on when it is ok:
//   KINEVO_TRY(cursor.OptionalInteger("seed", 0, kMax, &seed));
#define KINEVO_TRY(expr)                                                              \
  do {                                                                                \
    if (::kinevo::core::Status kinevo_try_status_ = (expr); !kinevo_try_status_.ok()) \
      return kinevo_try_status_;                                                      \
  } while (0)
