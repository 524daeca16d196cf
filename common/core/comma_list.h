#pragma once
// "a,b,,c" as {"a", "b", "c"}: the comma-separated lists of command lines
// and the environment (empty items dropped).

#include <string>
#include <vector>

namespace actformer {

std::vector<std::string> split_comma_list(const std::string& text);
// {"a", "b"} as "a,b": the other way round.
std::string join_comma_list(const std::vector<std::string>& items);

}  // namespace actformer
