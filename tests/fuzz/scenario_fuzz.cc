// Fuzz target: scenario file text → the scenario reader and each move's profile reader. Bad input
// must end in an InputError that keeps its contract; a crash, a sanitizer report, any other
// exception or a hang is a finding.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "glidepath/host/profiles/parse_profile.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/host/support/input_error.h"
#include "input_error_contract.h"

namespace {

constexpr const char* kFile = "fuzz.json";

void ReadEverything(const std::string& text) {
  const glidepath::host::Scenario scenario = glidepath::host::ParseScenario(text, kFile);
  for (const glidepath::host::MoveSpec& move : scenario.moves) {
    glidepath::host::ParseProfile(move.profile, kFile, move.pointer + "/profile");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    ReadEverything(text);
  } catch (const glidepath::host::InputError& error) {
    // Lenient parse (duplicates allowed, no exceptions) to check that the pointer names a value.
    glidepath::fuzz::CheckInputError(error, kFile, nlohmann::json::parse(text, nullptr, false));
  } catch (const std::exception& other) {
    glidepath::fuzz::Finding(std::string("exception other than InputError: ") + other.what());
  }
  return 0;
}
