// One deliberate memory or undefined-behaviour error per case, for the sanitizer preset's
// canary tests (tests/sanitizers/CMakeLists.txt). Each case must be stopped by a sanitizer.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <cstddef>
#include <cstdint>

namespace {

// Values the optimizer cannot see through.
volatile int g_index = 8;
volatile size_t g_count = 8;  // an unknown size leaves the overflow to ASan, not UBSan's object-size
volatile int g_big = 2147483647;
volatile int g_offset = 1;

int HeapOverflow() {
  int* values = static_cast<int*>(std::malloc(g_count * sizeof(int)));
  values[g_index] = 1;
  const int read = values[0];
  std::free(values);
  return read;
}

int UseAfterFree() {
  int* value = static_cast<int*>(std::malloc(sizeof(int)));
  *value = 1;
  std::free(value);
  return *value;
}

int Leak() {
  void* volatile lost = std::malloc(64);
  lost = nullptr;
  return 0;
}

int SignedOverflow() { return g_big + g_offset; }

int MisalignedLoad() {
  alignas(8) unsigned char bytes[16] = {};
  const int32_t* p = reinterpret_cast<const int32_t*>(bytes + g_offset);
  return *p;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: sanitizer_canary CASE\n");
    return 2;
  }
  const char* which = argv[1];
  int result = 0;
  if (std::strcmp(which, "heap-overflow") == 0) result = HeapOverflow();
  else if (std::strcmp(which, "use-after-free") == 0) result = UseAfterFree();
  else if (std::strcmp(which, "leak") == 0) result = Leak();
  else if (std::strcmp(which, "signed-overflow") == 0) result = SignedOverflow();
  else if (std::strcmp(which, "misaligned-load") == 0) result = MisalignedLoad();
  else {
    std::fprintf(stderr, "sanitizer_canary: unknown case %s\n", which);
    return 2;
  }
  // A leak is reported at exit, after this line: only the other cases must never get here.
  if (std::strcmp(which, "leak") != 0) std::printf("canary survived: %s (%d)\n", which, result);
  return 0;
}
