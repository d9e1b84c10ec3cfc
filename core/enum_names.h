// One name table per enumeration: the names a user types (flags, Python
// keywords, JSON values) and everything derived from them, so that parsing,
// printing and help texts cannot drift apart.
//
// An enumeration takes part by specialising EnumNames next to its
// declaration:
//
//   enum class Loss { kNone, kHuber, kCauchy };
//   template <>
//   struct EnumNames<Loss> {
//     static constexpr std::array<EnumName<Loss>, 3> kTable{{
//         {Loss::kNone, "none"}, {Loss::kHuber, "huber"},
//         {Loss::kCauchy, "cauchy"}}};
//   };
#ifndef LIEGRAPH_CORE_ENUM_NAMES_H_
#define LIEGRAPH_CORE_ENUM_NAMES_H_

#include <array>
#include <string>
#include <string_view>

#include "liegraph/core/status.h"

namespace liegraph {

template <typename Enum>
struct EnumName {
  Enum value;
  std::string_view name;
};

// Specialised for each enumeration that has names (see above).
template <typename Enum>
struct EnumNames;

// The name of `value` ("unknown" for a value outside the table).
template <typename Enum>
std::string_view NameOf(Enum value) {
  for (const EnumName<Enum>& entry : EnumNames<Enum>::kTable)
    if (entry.value == value) return entry.name;
  return "unknown";
}

// The value named `name`; false (and *value untouched) if there is none.
template <typename Enum>
bool ParseName(std::string_view name, Enum* value) {
  for (const EnumName<Enum>& entry : EnumNames<Enum>::kTable) {
    if (entry.name == name) {
      *value = entry.value;
      return true;
    }
  }
  return false;
}

// Every name in table order, e.g. "none, huber, cauchy".
template <typename Enum>
std::string NameList(std::string_view separator = ", ") {
  std::string list;
  for (const EnumName<Enum>& entry : EnumNames<Enum>::kTable) {
    if (!list.empty()) list += separator;
    list += entry.name;
  }
  return list;
}

// ParseName, or the error "unknown value 'x' for <option> (expected a, b)".
template <typename Enum>
Status ParseOption(std::string_view option, std::string_view name,
                   Enum* value) {
  if (ParseName(name, value)) return Status::Ok();
  return InvalidArgumentError("unknown value '" + std::string(name) + "' for " +
                              std::string(option) + " (expected " +
                              NameList<Enum>() + ")");
}

}  // namespace liegraph

#endif  // LIEGRAPH_CORE_ENUM_NAMES_H_
