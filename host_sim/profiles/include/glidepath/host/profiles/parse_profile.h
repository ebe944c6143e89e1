// ParseProfile: reads a scenario's `moves[i].profile` object into a ProfileSpec.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "glidepath/host/profiles/profile_spec.h"

namespace glidepath::host {

// Reads one profile object, for example {"type": "ease", "k1": 0.2, "k2": 0.8, "duration_s": 8}
// or {"type": "scurve", "v_max": 250, "a_max": 1500, "j_max": 20000, "fit": true}.
// Keys by type (each may add "fit": bool):
//   constant: duration_s            ease: k1, k2, duration_s        accel: t1, t2, duration_s
//   table: points [[tau, s], ...], duration_s                      trapezoid: v_max, a_max
//   scurve: v_max, a_max, j_max                                    optimal: optional v_path (no "fit")
// `file` and `pointer` (the JSON pointer of `j`, e.g. "/moves/0/profile") name the input in errors.
// Throws InputError, with the pointer of the offending value, for: a value that is not an object;
// a missing or unknown "type"; a missing required key or an unknown one (duration_s for trapezoid
// and scurve included: their duration follows from the limits); a value of the wrong JSON type;
// a non-finite number; duration_s <= 0; k1, k2, t1 or t2 outside [0, 1]; k1 > k2 or t1 > t2 (at
// k1 or t1); v_max, a_max, j_max or v_path <= 0; and table points that break FindTableProblem's rules
// (at the first offending point).
ProfileSpec ParseProfile(const nlohmann::json& j, const std::string& file,
                         const std::string& pointer);

}  // namespace glidepath::host
