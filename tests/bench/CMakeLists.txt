# tests/bench: Google Benchmark programs named *_bench; `./toolchain/dev bench` runs them all.
find_package(benchmark REQUIRED)

# modbus_bench: setpoint writes per second, Modbus TCP on loopback, against the tests' fake drive.
if(TARGET glidepath_modbus)
  add_executable(modbus_bench modbus_bench.cc)
  target_link_libraries(modbus_bench PRIVATE glidepath_fake_modbus_drive benchmark::benchmark)
endif()
