// Finding(): how a fuzz target reports a broken rule: a message, then abort() for libFuzzer.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace glidepath::fuzz {

[[noreturn]] inline void Finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

}  // namespace glidepath::fuzz
