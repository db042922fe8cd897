// Closed sets of values (an enum class numbered from 0) and their one registry: each value with
// its name, as the command line and the store spell it, and a one-line description. The CLI's
// choices and help and the docs' lists come from the registry. A set describes its values with a
// `switch` without `default`, so that -Wswitch names the description and every other place a new
// value must reach. Registries are built once and then only read: safe from any thread.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace depth_hints {

template <typename Enum>
struct NamedValue {
  Enum value;
  const char* name = nullptr;  // nullptr: not a value of the set (past its last enumerator)
  const char* description = "";
};

template <typename Enum>
using Registry = std::vector<NamedValue<Enum>>;

// The registry from a set's `describe` (a switch over its values, returning {} past the last):
// the values 0, 1, 2, ... until the first that `describe` does not know.
template <typename Enum, typename Describe>
Registry<Enum> MakeRegistry(Describe describe) {
  Registry<Enum> registry;
  for (int k = 0;; ++k) {
    NamedValue<Enum> entry = describe(static_cast<Enum>(k));
    if (entry.name == nullptr) return registry;
    entry.value = static_cast<Enum>(k);
    registry.push_back(entry);
  }
}

// The registry of a set: specialized beside each enum (declared in its header).
template <typename Enum>
const Registry<Enum>& RegistryOf();

template <typename Enum>
const char* NameOf(Enum value) {
  for (const NamedValue<Enum>& entry : RegistryOf<Enum>()) {
    if (entry.value == value) return entry.name;
  }
  return "";
}

// The value called `name`; nullopt for a name that is not in the set.
template <typename Enum>
std::optional<Enum> ValueNamed(std::string_view name) {
  for (const NamedValue<Enum>& entry : RegistryOf<Enum>()) {
    if (name == entry.name) return entry.value;
  }
  return std::nullopt;
}

template <typename Enum>
std::vector<std::string> NamesOf() {
  std::vector<std::string> names;
  for (const NamedValue<Enum>& entry : RegistryOf<Enum>()) names.emplace_back(entry.name);
  return names;
}

// "a, b or c": the names, for messages.
template <typename Enum>
std::string NameList() {
  std::string list;
  const std::vector<std::string> names = NamesOf<Enum>();
  for (size_t k = 0; k < names.size(); ++k) {
    list += (k == 0 ? "" : k + 1 == names.size() ? " or " : ", ") + names[k];
  }
  return list;
}

// The value called `name`; throws std::invalid_argument naming the choices when there is none.
template <typename Enum>
Enum RequireValueNamed(std::string_view name, const char* what) {
  if (const std::optional<Enum> value = ValueNamed<Enum>(name)) return *value;
  throw std::invalid_argument(std::string(what) + " '" + std::string(name) + "' is not one of " +
                              NameList<Enum>());
}

}  // namespace depth_hints
