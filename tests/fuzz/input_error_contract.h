// The contract every reader's InputError must keep, checked by the fuzz targets on each rejection.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "finding.h"
#include "glidepath/common/input_error.h"

namespace glidepath::fuzz {

// The error names `file`, says something (and what() says it too, as the CLI prints what()), and
// its pointer (if any) is a valid RFC 6901 pointer that names a value of `document`, or a
// missing member of a value that exists. The scenario, plan and map targets all check it.
inline void CheckInputError(const glidepath::InputError& error, const std::string& file,
                            const nlohmann::json& document) {
  if (error.file() != file) Finding("InputError names file \"" + error.file() + "\", not \"" + file + "\"");
  if (error.message().empty()) Finding("InputError with an empty message at \"" + error.pointer() + "\"");
  if (std::string(error.what()).find(error.message()) == std::string::npos) Finding("InputError what() lacks its message");
  if (error.pointer().empty() || document.is_discarded()) return;
  nlohmann::json::json_pointer pointer;
  try {
    pointer = nlohmann::json::json_pointer(error.pointer());
  } catch (const nlohmann::json::exception&) {
    Finding("InputError pointer \"" + error.pointer() + "\" is not a valid JSON pointer");
  }
  if (document.contains(pointer)) return;
  if (!pointer.empty() && document.contains(pointer.parent_pointer())) return;
  Finding("InputError pointer \"" + error.pointer() + "\" names nothing in the input (" + error.message() + ")");
}

}  // namespace glidepath::fuzz
