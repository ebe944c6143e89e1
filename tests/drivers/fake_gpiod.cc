// fake_gpiod: chips and lines in memory, with the request and value semantics of libgpiod v1.
#include "fake_gpiod.h"

#include <gpiod.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <map>
#include <memory>

namespace fake_gpiod::detail {
struct ChipState;
}  // namespace fake_gpiod::detail

// The opaque libgpiod types, as the double defines them.
struct gpiod_line {
  fake_gpiod::detail::ChipState* chip = nullptr;
  unsigned offset = 0;
  bool requested = false;
  bool output = false;
  bool active_low = false;
  int physical = 0;
  std::string consumer;  // ours once requested; someone else's when busy
  bool busy = false;
  int fail_after = -1;
};

struct gpiod_chip {
  fake_gpiod::detail::ChipState* state = nullptr;
};

namespace fake_gpiod::detail {
struct ChipState {
  std::string name;
  std::string label;
  std::vector<std::unique_ptr<gpiod_line>> lines;
};
}  // namespace fake_gpiod::detail

namespace {

using FakeChipState = fake_gpiod::detail::ChipState;

struct World {
  std::vector<std::unique_ptr<FakeChipState>> chips;
  std::vector<fake_gpiod::Request> requests;
  std::vector<fake_gpiod::Event> events;
  int open_chips = 0;
  std::function<int64_t()> clock;
};


World& world() {
  static World w;
  return w;
}

int64_t Now() { return world().clock ? world().clock() : 0; }

FakeChipState* FindChip(const std::string& descriptor) {
  for (auto& chip : world().chips) {
    const std::string number = chip->name.substr(chip->name.find_first_of("0123456789"));
    if (descriptor == chip->name || descriptor == "/dev/" + chip->name || descriptor == chip->label ||
        descriptor == number) {
      return chip.get();
    }
  }
  return nullptr;
}

gpiod_line& Line(const std::string& chip, unsigned offset) { return *FindChip(chip)->lines.at(offset); }

}  // namespace

namespace fake_gpiod {

void Reset() { world() = World(); }

void AddChip(const std::string& name, const std::string& label, unsigned lines) {
  auto chip = std::make_unique<FakeChipState>();
  chip->name = name;
  chip->label = label;
  for (unsigned i = 0; i < lines; ++i) {
    chip->lines.push_back(std::make_unique<gpiod_line>());
    chip->lines.back()->chip = chip.get();
    chip->lines.back()->offset = i;
  }
  world().chips.push_back(std::move(chip));
}

void SetBusy(const std::string& chip, unsigned offset, const std::string& consumer) {
  gpiod_line& line = Line(chip, offset);
  line.busy = true;
  line.consumer = consumer;
}

void SetClock(std::function<int64_t()> clock) { world().clock = std::move(clock); }
void SetPhysical(const std::string& chip, unsigned offset, int level) { Line(chip, offset).physical = level; }
void FailSetAfter(const std::string& chip, unsigned offset, int n) { Line(chip, offset).fail_after = n; }
std::vector<Request> Requests() { return world().requests; }
std::vector<Event> Events() { return world().events; }
std::vector<Event> EventsSince(size_t first) {
  const auto& all = world().events;
  return std::vector<Event>(all.begin() + static_cast<std::ptrdiff_t>(std::min(first, all.size())), all.end());
}
int Physical(const std::string& chip, unsigned offset) { return Line(chip, offset).physical; }
bool IsRequested(const std::string& chip, unsigned offset) { return Line(chip, offset).requested; }
int OpenChips() { return world().open_chips; }

}  // namespace fake_gpiod

extern "C" {

struct gpiod_chip* gpiod_chip_open_lookup(const char* descr) {
  FakeChipState* state = FindChip(descr);
  if (state == nullptr) {
    errno = ENOENT;
    return nullptr;
  }
  ++world().open_chips;
  return new gpiod_chip{state};
}

void gpiod_chip_close(struct gpiod_chip* chip) {
  // As libgpiod v1: closing the chip releases whatever is still requested on it.
  for (auto& line : chip->state->lines) {
    if (line->requested) {
      line->requested = false;
      line->consumer.clear();
    }
  }
  --world().open_chips;
  delete chip;
}

unsigned int gpiod_chip_num_lines(struct gpiod_chip* chip) {
  return static_cast<unsigned>(chip->state->lines.size());
}

struct gpiod_line* gpiod_chip_get_line(struct gpiod_chip* chip, unsigned int offset) {
  if (offset >= chip->state->lines.size()) {
    errno = EINVAL;
    return nullptr;
  }
  return chip->state->lines[offset].get();
}

int gpiod_line_request(struct gpiod_line* line, const struct gpiod_line_request_config* config, int default_val) {
  world().requests.push_back({line->chip->name, line->offset, config->consumer ? config->consumer : "",
                              config->request_type, config->flags, default_val});
  if (line->busy || line->requested) {
    errno = EBUSY;
    return -1;
  }
  line->requested = true;
  line->consumer = config->consumer ? config->consumer : "";
  line->output = config->request_type == GPIOD_LINE_REQUEST_DIRECTION_OUTPUT;
  line->active_low = (config->flags & GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW) != 0;
  if (line->output) {
    line->physical = (default_val != 0) != line->active_low ? 1 : 0;
    world().events.push_back({line->chip->name, line->offset, default_val != 0 ? 1 : 0, line->physical, Now()});
  }
  return 0;
}

void gpiod_line_release(struct gpiod_line* line) {
  line->requested = false;
  line->consumer.clear();
}

int gpiod_line_set_value(struct gpiod_line* line, int value) {
  if (!line->requested || !line->output) {
    errno = EPERM;
    return -1;
  }
  if (line->fail_after == 0) {
    errno = EIO;
    return -1;
  }
  if (line->fail_after > 0) --line->fail_after;
  line->physical = (value != 0) != line->active_low ? 1 : 0;
  world().events.push_back({line->chip->name, line->offset, value != 0 ? 1 : 0, line->physical, Now()});
  return 0;
}

int gpiod_line_get_value(struct gpiod_line* line) {
  if (!line->requested) {
    errno = EPERM;
    return -1;
  }
  return (line->physical != 0) != line->active_low ? 1 : 0;
}

const char* gpiod_line_consumer(struct gpiod_line* line) {
  return line->consumer.empty() ? nullptr : line->consumer.c_str();
}

}  // extern "C"
