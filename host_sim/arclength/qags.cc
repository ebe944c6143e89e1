// The arc-length oracle: GSL's QAGS over each piece, independent of the project's own quadrature.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_poly.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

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
  // |C'| has a kink (not just a small value) only where every component of C' vanishes, so the
  // roots of each component's quadratic inside (u0, u1) are given to QAGP as break points: a
  // superset, found by GSL's own solver, independent of the splitting the project's methods do.
  // Without them QAGS can miss a kink and still report a small error (seen: 1e-7 off, claiming 1e-13).
  std::vector<double> points = {u0};
  for (int i = 0; i < axes; ++i) {
    double r0 = 0.0, r1 = 0.0;
    const int roots = gsl_poly_solve_quadratic(3.0 * piece.a[i], 2.0 * piece.b[i], piece.c[i], &r0, &r1);
    for (int k = 0; k < roots; ++k) {
      const double r = k == 0 ? r0 : r1;
      if (r > u0 && r < u1) points.push_back(r);
    }
  }
  std::sort(points.begin() + 1, points.end());
  // Roots of different components at one cusp agree only to rounding: keep one of each cluster,
  // since intervals of a few ulps make QAGP give up.
  const double merge = 1e-9 * (u1 - u0);
  std::vector<double> breaks = {u0};
  for (double p : points) {
    if (p - breaks.back() > merge && u1 - p > merge) breaks.push_back(p);
  }
  breaks.push_back(u1);
  double value = 0.0, abserr = 0.0;
  // GSL's default handler aborts; report failures through the status instead, for this call only.
  gsl_error_handler_t* previous = gsl_set_error_handler_off();
  const int status = gsl_integration_qagp(&f, breaks.data(), breaks.size(), 0.0, relative_tolerance,
                                          kWorkspaceIntervals, workspace.get(), &value, &abserr);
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
