// BuildProfile: one switch from the scenario's profile spec to the reference profile factories.
#include "glidepath/host/profiles/build_profile.h"

#include <stdexcept>

namespace glidepath::host {

Profile BuildProfile(const ProfileSpec& spec, double length) {
  switch (spec.type) {
    case ProfileType::kConstant:
      return Profile::Constant(spec.duration_s);
    case ProfileType::kEase:
      return Profile::Ease(spec.k1, spec.k2, spec.duration_s);
    case ProfileType::kAccel:
      return Profile::Accel(spec.t1, spec.t2, spec.duration_s);
    case ProfileType::kTable:
      return Profile::Table(spec.points, spec.duration_s, spec.rest_points);
    case ProfileType::kTrapezoid:
      return Profile::Trapezoid(length, spec.v_max, spec.a_max);
    case ProfileType::kScurve:
      return Profile::Scurve(length, spec.v_max, spec.a_max, spec.j_max);
  }
  throw std::invalid_argument("unknown profile type");
}

}  // namespace glidepath::host
