// Fuzz target: Modbus map text → ParseMapText → ParseModbusMap → the link budget at several tick
// rates. A bad map must end in a InputError that keeps its contract; a map that is accepted must
// give a layout the driver can use as it is (requests within the protocol's limits, every polled
// register inside a read block): anything else, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <set>
#include <string>

#include <modbus.h>

#include "glidepath/common/input_error.h"
#include "glidepath/drivers/map_node.h"
#include "glidepath/drivers/modbus/link_budget.h"
#include "glidepath/drivers/modbus/modbus_map.h"
#include "input_error_contract.h"

namespace {

namespace drivers = glidepath::drivers;
using glidepath::fuzz::Finding;

constexpr const char* kFile = "fuzz_map.json";

bool Covered(const drivers::DriveLayout& drive, drivers::RegisterTable table, int address) {
  for (const drivers::DriveLayout::ReadBlock& block : drive.reads) {
    if (block.table == table && address >= block.start && address < block.start + block.count) return true;
  }
  return false;
}

void CheckLayout(const drivers::ModbusMap& map) {
  if (map.axes.empty() || map.links.empty()) Finding("accepted map without axes or links");
  std::set<std::string> names;
  size_t axes_in_drives = 0;
  for (const drivers::AxisMap& axis : map.axes) {
    if (!names.insert(axis.name).second) Finding("two axes named " + axis.name);
    if (axis.link >= map.links.size()) Finding("axis " + axis.name + " on a link that does not exist");
    if (axis.scale.numerator == 0 || axis.scale.denominator <= 0) Finding("axis " + axis.name + " has a zero scale");
  }
  for (const drivers::DriveLayout& drive : map.drives) {
    if (drive.axes.empty()) Finding("drive " + drive.label + " without axes");
    axes_in_drives += drive.axes.size();
    const int registers = 2 * static_cast<int>(drive.axes.size());
    // One write-multiple-registers request carries every target of the slave.
    if (registers > MODBUS_MAX_WRITE_REGISTERS) {
      Finding("drive " + drive.label + " needs a write of " + std::to_string(registers) +
              " registers, beyond the protocol's " + std::to_string(MODBUS_MAX_WRITE_REGISTERS));
    }
    if (drive.target_start < 0 || drive.target_start + registers > 65536) Finding("target block beyond 65535");
    for (size_t k = 0; k < drive.axes.size(); ++k) {
      const drivers::AxisMap& axis = map.axes.at(drive.axes[k]);
      if (axis.target_register != drive.target_start + 2 * static_cast<int>(k)) Finding("target block not contiguous");
      if (axis.link != drive.link || axis.slave != drive.slave) Finding("axis in the wrong drive");
      // The driver asserts this (ModbusDriver's read-back lookup): a gap would abort the run.
      if (!Covered(drive, axis.status.table, axis.status.address) ||
          !Covered(drive, axis.actual.table, axis.actual.address) ||
          !Covered(drive, axis.actual.table, axis.actual.address + 1)) {
        Finding("axis " + axis.name + ": a status or actual register is in no read block");
      }
    }
    for (const drivers::DriveLayout::ReadBlock& block : drive.reads) {
      if (block.count < 1 || block.count > MODBUS_MAX_READ_REGISTERS || block.start < 0 ||
          block.start + block.count > 65536) {
        Finding("read block " + std::to_string(block.start) + "+" + std::to_string(block.count) + " out of range");
      }
    }
  }
  if (axes_in_drives != map.axes.size()) Finding("an axis in no drive, or in two");
  for (uint32_t tick_hz : {1u, 100u, 1000u, 20000u, 1000000u}) {
    const drivers::LinkBudget budget = drivers::PlanLinkBudget(map, tick_hz);
    if (budget.send_every_ticks < 1) Finding("link budget sends every 0th tick");
    if (budget.cycle_ns < 0) Finding("negative link cycle time");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    CheckLayout(drivers::ParseModbusMap(drivers::ParseMapText(text, kFile), kFile));
  } catch (const glidepath::InputError& error) {
    glidepath::fuzz::CheckInputError(error, kFile, nlohmann::json::parse(text, nullptr, false));
  } catch (const std::exception& other) {
    Finding(std::string("exception other than InputError: ") + other.what());
  }
  return 0;
}
