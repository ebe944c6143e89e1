// fake_gpiod: a libgpiod v1 test double (the functions the GPIO driver calls) and its control API.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

// The double defines, with C linkage, the libgpiod v1 functions that drivers/gpio uses:
// gpiod_chip_open_lookup, gpiod_chip_close, gpiod_chip_num_lines, gpiod_chip_get_line,
// gpiod_line_request, gpiod_line_release, gpiod_line_set_value, gpiod_line_get_value,
// gpiod_line_consumer. Linked in place of libgpiod, it records every request and every value.
namespace fake_gpiod {

// Forgets every chip, request and event.
void Reset();
// A chip reachable by `name` (as gpiochip0, /dev/gpiochip0 and its number) and by `label`.
void AddChip(const std::string& name, const std::string& label, unsigned lines);
// The line is held by another consumer: requests fail with EBUSY.
void SetBusy(const std::string& chip, unsigned offset, const std::string& consumer);
// The physical level an input line reads (before active-low).
void SetPhysical(const std::string& chip, unsigned offset, int level);
// The next `n` set_value calls on the line succeed, then they fail with EIO (-1: never fail).
void FailSetAfter(const std::string& chip, unsigned offset, int n);

struct Request {
  std::string chip;
  unsigned offset;
  std::string consumer;
  int request_type;
  int flags;
  int default_value;
};
std::vector<Request> Requests();

// Stamps events with this clock (the driver's, in tests that check pulse timing); default 0.
void SetClock(std::function<int64_t()> clock);

// One level set, in call order. `physical` is after active-low.
struct Event {
  std::string chip;
  unsigned offset;
  int logical;
  int physical;
  int64_t time_ns;
};
std::vector<Event> Events();
std::vector<Event> EventsSince(size_t first);  // Events() from index `first` on

int Physical(const std::string& chip, unsigned offset);
bool IsRequested(const std::string& chip, unsigned offset);
int OpenChips();

}  // namespace fake_gpiod
