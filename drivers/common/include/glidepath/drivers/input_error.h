// InputError for the drivers' code: the one error type lives below host_sim and drivers, in
// common/.
#pragma once

#include "glidepath/common/input_error.h"
