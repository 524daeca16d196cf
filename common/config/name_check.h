#pragma once
// A command-line check made from a parse function of a vocabulary (a
// Result-returning parse_*: vocabulary.h, codec_names.h, ...): CLI11 refuses
// the value with the parse's own message, when the command line is parsed.

#include <string>

#include <CLI/CLI.hpp>

namespace actformer::config {

template <class Parse>
CLI::Validator name_check(Parse parse, const std::string& what = "NAME") {
  return CLI::Validator(
      [parse](std::string& value) {
        auto parsed = parse(value);
        return parsed.is_ok() ? std::string() : parsed.status().message();
      },
      what);
}

}  // namespace actformer::config
