// Private to core/project: what the project writer (project_writer.cpp),
// reader (project_reader.cpp) and file functions (project_io.cpp) share — the
// names enums have in the file, and the two halves of the format. Include it
// nowhere else; the public API is core/project/project_io.h.
#pragma once

#include <cassert>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "core/base/status.h"
#include "core/curve/curve_names.h"
#include "core/project/project.h"

namespace kinevo::core::project_format {

inline constexpr std::string_view kFormatTag = "kinevo-project";

inline constexpr EnumName<NodeKind> kNodeKinds[] = {{NodeKind::kGroup, "group"},
                                                    {NodeKind::kCharacter, "character"},
                                                    {NodeKind::kProp, "prop"},
                                                    {NodeKind::kCamera, "camera"}};
inline constexpr EnumName<PropKind> kPropKinds[] = {{PropKind::kBox, "box"},
                                                    {PropKind::kTarget, "target"},
                                                    {PropKind::kDoor, "door"},
                                                    {PropKind::kBarrier, "barrier"},
                                                    {PropKind::kBridge, "bridge"}};
// The same suffixes as DofKindSuffix (DOF names end in them).
inline constexpr EnumName<DofKind> kDofKinds[] = {
    {DofKind::kRotateX, "rx"},    {DofKind::kRotateY, "ry"},    {DofKind::kRotateZ, "rz"},
    {DofKind::kTranslateX, "tx"}, {DofKind::kTranslateY, "ty"}, {DofKind::kTranslateZ, "tz"}};
inline constexpr EnumName<RotationOrder> kRotationOrders[] = {
    {RotationOrder::kXYZ, "XYZ"}, {RotationOrder::kXZY, "XZY"}, {RotationOrder::kYXZ, "YXZ"},
    {RotationOrder::kYZX, "YZX"}, {RotationOrder::kZXY, "ZXY"}, {RotationOrder::kZYX, "ZYX"}};
// The curve enums' names are shared with the editor (core/curve/curve_names.h).
inline constexpr const auto& kInterpolations = kInterpolationNames;
inline constexpr const auto& kHandleTypes = kHandleTypeNames;
inline constexpr const auto& kExtrapolations = kExtrapolationNames;
inline constexpr EnumName<ChannelKind> kChannelKinds[] = {
    {ChannelKind::kDof, "dof"}, {ChannelKind::kEnvironment, "environment"}};
inline constexpr EnumName<CycleMode> kCycleModes[] = {{CycleMode::kNone, "none"},
                                                      {CycleMode::kRepeat, "repeat"},
                                                      {CycleMode::kRepeatOffset, "repeat_offset"},
                                                      {CycleMode::kMirror, "mirror"}};
inline constexpr EnumName<PlayMode> kPlayModes[] = {
    {PlayMode::kOnce, "once"}, {PlayMode::kLoop, "loop"}, {PlayMode::kPingPong, "ping_pong"}};

template <typename E, size_t N>
std::string_view NameOf(const EnumName<E> (&table)[N], E value) {
  for (const EnumName<E>& e : table) {
    if (e.value == value) return e.name;
  }
  assert(false && "enum value missing from its name table");
  return table[0].name;
}

// The value named `name`, or nullopt for a name outside the table.
template <typename E, size_t N>
std::optional<E> ValueOf(const EnumName<E> (&table)[N], std::string_view name) {
  for (const EnumName<E>& e : table) {
    if (e.name == name) return e.value;
  }
  return std::nullopt;
}

// "a, b or c".
template <typename E, size_t N>
std::string Choices(const EnumName<E> (&table)[N]) {
  std::string s;
  for (size_t i = 0; i < N; ++i) {
    if (i > 0) s += i + 1 == N ? " or " : ", ";
    s += table[i].name;
  }
  return s;
}

// The file text (docs/FILE_FORMAT.md), and in `issue` (when not null) the
// first value that would not read back, e.g. "/scene/props/0/size/1 is NaN,
// not a number a file can hold"; empty when every value is writable.
std::string WriteProject(const Project& project, std::string* issue);
// Parses and checks a whole document; errors start with `source`.
Expected<Project> ParseProject(std::string_view text, const std::string& source);

}  // namespace kinevo::core::project_format
