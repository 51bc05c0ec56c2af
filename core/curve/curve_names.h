// The names of the curve enums as project files, UI scripts and the editor
// spell them ("bezier", "auto_clamped"). One table per enum, shared by
// core/project/project_io.cpp (the file format: changing a name here changes
// the format) and the editor, so no module keeps a private copy.
#pragma once

#include <optional>
#include <string_view>

#include "core/curve/curve.h"

namespace kinevo::core {

// One row of an enum's name table.
template <typename E>
struct EnumName {
  E value;
  std::string_view name;
};

// In enum order (the tables are indexable by the enum's value).
inline constexpr EnumName<Interpolation> kInterpolationNames[] = {
    {Interpolation::kConstant, "constant"},
    {Interpolation::kLinear, "linear"},
    {Interpolation::kBezier, "bezier"},
    {Interpolation::kEasing, "easing"}};
inline constexpr EnumName<HandleType> kHandleTypeNames[] = {
    {HandleType::kFree, "free"},
    {HandleType::kAligned, "aligned"},
    {HandleType::kVector, "vector"},
    {HandleType::kAuto, "auto"},
    {HandleType::kAutoClamped, "auto_clamped"}};
inline constexpr EnumName<Extrapolation> kExtrapolationNames[] = {
    {Extrapolation::kConstant, "constant"},
    {Extrapolation::kLinear, "linear"},
    {Extrapolation::kCycle, "cycle"}};

// The name of a value ("bezier"); the returned view points at a literal, so
// .data() is a NUL-terminated C string.
std::string_view InterpolationName(Interpolation interpolation);
std::string_view HandleTypeName(HandleType type);
std::string_view ExtrapolationName(Extrapolation extrapolation);

// The value a name spells (exactly as the tables do); nullopt for any other text.
std::optional<Interpolation> ParseInterpolation(std::string_view name);
std::optional<HandleType> ParseHandleType(std::string_view name);
std::optional<Extrapolation> ParseExtrapolation(std::string_view name);

}  // namespace kinevo::core
