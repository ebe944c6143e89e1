# tests/bench: Google Benchmark programs named *_bench; `./toolchain/dev bench` runs them all.
# Benchmarks measure the host they run on; a cross build (run under an emulator) has none, and
# the asan preset turns them off (GLIDEPATH_BENCHMARKS=OFF): sanitized timings measure nothing.
option(GLIDEPATH_BENCHMARKS "build the benchmarks under tests/bench" ON)
if(CMAKE_CROSSCOMPILING OR NOT GLIDEPATH_BENCHMARKS)
  message(STATUS "tests/bench: benchmarks skipped in this build (host builds only, GLIDEPATH_BENCHMARKS=ON)")
  return()
endif()
find_package(benchmark REQUIRED)

# modbus_bench: setpoint writes per second, Modbus TCP on loopback, against the tests' fake drive.
if(TARGET glidepath_modbus)
  add_executable(modbus_bench modbus_bench.cc)
  target_link_libraries(modbus_bench PRIVATE glidepath_fake_modbus_drive benchmark::benchmark)
endif()

# interpolator_bench: Interpolator::Tick() for 1, 3, 6 and 8 axes beside direct Horner evaluation
# in double; its --probe mode is what toolchain/callgrind_tick.sh counts.
add_executable(interpolator_bench interpolator_bench.cc)
target_link_libraries(interpolator_bench PRIVATE glidepath::core benchmark::benchmark)
target_compile_options(interpolator_bench PRIVATE -Wall -Wextra -Werror)

# pipeline_bench: plan blob -> planner stage -> queue -> interpolator in axis-ticks/s, beside
# direct C(u(L s(tau))) in double per tick, and the host's plan + certify; --write-one-hour FILE.
add_executable(pipeline_bench pipeline_bench.cc)
target_link_libraries(pipeline_bench PRIVATE glidepath::host benchmark::benchmark)
target_compile_options(pipeline_bench PRIVATE -Wall -Wextra -Werror)

# csv_bench: setpoints.csv and trace.csv rows per second (integer formatting) beside the
# per-row to_chars(double) baseline; trace.csv with --trace-every 1 and 10.
add_executable(csv_bench csv_bench.cc)
target_link_libraries(csv_bench PRIVATE glidepath::host benchmark::benchmark)
target_compile_options(csv_bench PRIVATE -Wall -Wextra -Werror)

# optimal_bench: planning chains of short "optimal" segments with blends (per segment, per
# second of motion, peak RSS).
add_executable(optimal_bench optimal_bench.cc)
target_link_libraries(optimal_bench PRIVATE glidepath::host benchmark::benchmark)
target_compile_options(optimal_bench PRIVATE -Wall -Wextra -Werror)
