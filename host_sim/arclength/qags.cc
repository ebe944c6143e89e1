// The arc-length oracle: GSL's QAGS over each piece, independent of the project's own quadrature.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "glidepath/host/arclength/methods.h"

namespace glidepath::host {

namespace {

struct Integrand {
  const CubicPiece* piece;
  int axes;
  std::int64_t evaluations;
};

double Speed(double u, void* params) {
  auto* integrand = static_cast<Integrand*>(params);
  ++integrand->evaluations;
  return PieceSpeed(*integrand->piece, integrand->axes, u);
}

constexpr std::size_t kWorkspaceIntervals = 2000;

}  // namespace

ArcLengthResult QagsPieceLength(const CubicPiece& piece, int axes, double u0, double u1, double relative_tolerance) {
  std::unique_ptr<gsl_integration_workspace, decltype(&gsl_integration_workspace_free)> workspace(
      gsl_integration_workspace_alloc(kWorkspaceIntervals), &gsl_integration_workspace_free);
  if (!workspace) throw std::runtime_error("QAGS: cannot allocate its workspace");
  Integrand integrand{&piece, axes, 0};
  gsl_function f{&Speed, &integrand};
  double value = 0.0, abserr = 0.0;
  // GSL's default handler aborts; report failures through the status instead, for this call only.
  gsl_error_handler_t* previous = gsl_set_error_handler_off();
  const int status =
      gsl_integration_qags(&f, u0, u1, 0.0, relative_tolerance, kWorkspaceIntervals, workspace.get(), &value, &abserr);
  gsl_set_error_handler(previous);
  // Roundoff may stop QAGS a little short of 1e-13; its estimate still says how close it came.
  if (status != GSL_SUCCESS && !(status == GSL_EROUND && abserr <= 100.0 * relative_tolerance * std::fabs(value))) {
    throw std::runtime_error(std::string("QAGS: ") + gsl_strerror(status));
  }
  ArcLengthResult result;
  result.length = value;
  result.evaluations = integrand.evaluations;
  result.error_estimate = abserr;
  return result;
}

ArcLengthResult QagsLength(const Path& path, double relative_tolerance) {
  ArcLengthResult result;
  result.error_estimate = 0.0;
  for (const CubicPiece& piece : path.pieces()) {
    const ArcLengthResult part = QagsPieceLength(piece, path.axis_count(), 0.0, 1.0, relative_tolerance);
    result.length += part.length;
    result.evaluations += part.evaluations;
    result.error_estimate += part.error_estimate;
  }
  return result;
}

}  // namespace glidepath::host
