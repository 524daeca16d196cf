#pragma once
// One name table for a vocabulary that crosses a process or a file (an enum
// of record.proto or of the IDL): the names command lines, logs and JSON
// use, and the way back, which refuses an unknown name by listing the known
// ones.

#include <array>
#include <string>
#include <string_view>
#include <utility>

#include "common/core/status.h"

namespace actformer {

template <class Enum, std::size_t N>
struct NameTable {
  const char* what;  // "mode", "selector", ...: how the error names the vocabulary
  std::array<std::pair<Enum, const char*>, N> entries;

  // The name of `value`; "unknown" if the table has none.
  const char* name(Enum value) const {
    for (const auto& [e, n] : entries) {
      if (e == value) return n;
    }
    return "unknown";
  }

  // The value of `name`; invalid_argument naming every known name otherwise.
  Result<Enum> parse(std::string_view name) const {
    for (const auto& [e, n] : entries) {
      if (name == n) return e;
    }
    return Status::invalid_argument(std::string(what) + " must be " + known() + ", got '" + std::string(name) + "'");
  }

  // "a, b or c".
  std::string known() const {
    std::string list;
    for (std::size_t i = 0; i < N; ++i) list += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(entries[i].second);
    return list;
  }

  std::array<const char*, N> names() const {
    std::array<const char*, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = entries[i].second;
    return out;
  }
};

}  // namespace actformer
