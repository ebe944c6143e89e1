// The contract of a driver map's MapError, checked by the map fuzz targets on each rejection.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "glidepath/drivers/map_error.h"
#include "finding.h"

namespace glidepath::fuzz {

// As CheckInputError: names the file, says something, and points into the document (or at a
// missing member of a value that exists). what() is "FILE: POINTER: message", as the CLI prints.
inline void CheckMapError(const drivers::MapError& error, const std::string& file, const nlohmann::json& document) {
  if (error.file() != file) Finding("MapError names file \"" + error.file() + "\", not \"" + file + "\"");
  if (error.message().empty()) Finding("MapError with an empty message at \"" + error.pointer() + "\"");
  if (std::string(error.what()).find(error.message()) == std::string::npos) Finding("MapError what() lacks its message");
  if (error.pointer().empty() || document.is_discarded()) return;
  nlohmann::json::json_pointer pointer;
  try {
    pointer = nlohmann::json::json_pointer(error.pointer());
  } catch (const nlohmann::json::exception&) {
    Finding("MapError pointer \"" + error.pointer() + "\" is not a valid JSON pointer");
  }
  if (document.contains(pointer)) return;
  if (!pointer.empty() && document.contains(pointer.parent_pointer())) return;
  Finding("MapError pointer \"" + error.pointer() + "\" names nothing in the map (" + error.message() + ")");
}

}  // namespace glidepath::fuzz
