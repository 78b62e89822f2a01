// Names of enum values for the command line and reports: one table per enum gives both directions,
// and an unknown name gets an error that lists the choices ("unknown shape 'x' (choose a, b or c)").
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "core/error.h"

namespace wrinkle {

template <class E>
using EnumNames = std::span<const std::pair<E, const char*>>;

template <class E>
Result<E> parseEnum(EnumNames<E> names, std::string_view what, std::string_view name) {
  std::string choices;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (name == names[i].second) return names[i].first;
    choices += i == 0 ? "" : i + 1 == names.size() ? " or " : ", ";
    choices += names[i].second;
  }
  return Error{"unknown " + std::string(what) + " '" + std::string(name) + "' (choose " + choices + ")"};
}

template <class E>
const char* enumName(EnumNames<E> names, E value) {
  for (const auto& [v, n] : names)
    if (v == value) return n;
  return "?";
}

}  // namespace wrinkle
