#include "core/curve/curve_names.h"

namespace kinevo::core {
namespace {

template <typename E, size_t N>
std::string_view NameIn(const EnumName<E> (&table)[N], E value) {
  for (const EnumName<E>& e : table) {
    if (e.value == value) return e.name;
  }
  return "?";
}

template <typename E, size_t N>
std::optional<E> ParseIn(const EnumName<E> (&table)[N], std::string_view name) {
  for (const EnumName<E>& e : table) {
    if (e.name == name) return e.value;
  }
  return std::nullopt;
}

}  // namespace

std::string_view InterpolationName(Interpolation interpolation) {
  return NameIn(kInterpolationNames, interpolation);
}
std::string_view HandleTypeName(HandleType type) {
  return NameIn(kHandleTypeNames, type);
}
std::string_view ExtrapolationName(Extrapolation extrapolation) {
  return NameIn(kExtrapolationNames, extrapolation);
}

std::optional<Interpolation> ParseInterpolation(std::string_view name) {
  return ParseIn(kInterpolationNames, name);
}
std::optional<HandleType> ParseHandleType(std::string_view name) {
  return ParseIn(kHandleTypeNames, name);
}
std::optional<Extrapolation> ParseExtrapolation(std::string_view name) {
  return ParseIn(kExtrapolationNames, name);
}

}  // namespace kinevo::core
