# Google Benchmark programs: every *_bench.cc here is one executable named after it. Run them with
# ./toolchain/dev bench; they are never part of ctest.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(source IN LISTS bench_sources)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE glidepath::core benchmark::benchmark)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror)
endforeach()
