// Must not compile with the scenario stage's include path: host_sim does not see the drivers.
#include "glidepath/drivers/modbus/modbus_driver.h"
