# Canaries for the sanitizer build: each case commits one error that the asan preset must catch
# and stop on, so that a preset that silently lost its -fsanitize flags fails CI.
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address" OR NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*undefined")
  return()
endif()

add_executable(sanitizer_canary sanitizer_canary.cc)
# The errors must survive the optimizer to reach the sanitizers.
target_compile_options(sanitizer_canary PRIVATE -O1)

foreach(case_and_report IN ITEMS
    "heap-overflow|AddressSanitizer: heap-buffer-overflow"
    "use-after-free|AddressSanitizer: heap-use-after-free"
    "leak|LeakSanitizer: detected memory leaks"
    "signed-overflow|runtime error: signed integer overflow"
    "misaligned-load|runtime error: load of misaligned address")
  string(REPLACE "|" ";" parts "${case_and_report}")
  list(GET parts 0 case)
  list(GET parts 1 report)
  add_test(NAME sanitizers.catch.${case} COMMAND sanitizer_canary ${case})
  # Passes only on the sanitizer's report; "survived" means the error went on unnoticed, which
  # for UBSan would mean -fno-sanitize-recover=all is missing.
  set_tests_properties(sanitizers.catch.${case} PROPERTIES
    PASS_REGULAR_EXPRESSION "${report}" FAIL_REGULAR_EXPRESSION "canary survived")
endforeach()
