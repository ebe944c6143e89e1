// Fixed point against double: every profile type encoded, evaluated by the core on 100,000
// seeded random tau, and compared with the reference (|s_fixed - s_double| <= 2^-24).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "glidepath/host/profiles/encode_profile.h"
#include "glidepath/host/profiles/profile.h"
#include "glidepath/profile/evaluate_profile.h"

namespace glidepath::host {
namespace {

constexpr double kTauScale = 1073741824.0;   // 2^30
constexpr double kRateScale = 4294967296.0;  // 2^32
const double kBound = std::ldexp(1.0, -24);

struct Deviation {
  double s = 0;
  double ds = 0;  // relative to 1 + max ds/dtau
};

// The largest deviations of the core from the reference over `samples` random tau (plus both
// ends), with every fixed-point sample also checked for the ranges the core promises.
Deviation Compare(const Profile& p, int samples, std::mt19937_64& rng) {
  const ProfileDesc desc = EncodeProfile(p);
  EXPECT_EQ(desc.Validate(), Status::Ok());
  double max_rate = 0, max_bend = 0;
  for (int i = 0; i <= 4096; ++i) {
    const ProfileState st = p.Evaluate(i / 4096.0);
    max_rate = std::max(max_rate, st.ds_dtau);
    max_bend = std::max(max_bend, std::abs(st.d2s_dtau2));
  }
  for (const ReferencePiece& piece : p.pieces()) {
    for (double t : {piece.tau_begin, piece.tau_end}) {
      max_bend = std::max(max_bend, std::abs(EvaluateReferencePiece(piece, t).d2s_dtau2));
    }
  }
  std::uniform_int_distribution<int32_t> tau_raw(0, int32_t{1} << 30);
  Deviation dev;
  for (int i = 0; i < samples + 2; ++i) {
    const int32_t raw = i == 0 ? 0 : (i == 1 ? int32_t{1} << 30 : tau_raw(rng));
    const ProfileSample fixed = EvaluateProfile(desc.view(), UnitQ2_30::FromRaw(raw));
    const ProfileState ref = p.Evaluate(raw / kTauScale);
    const double s = fixed.s.raw() / kTauScale;
    dev.s = std::max(dev.s, std::abs(s - ref.s));
    // Within 2^-31 of a breakpoint that Q2.30 cannot hold exactly, the core may use the
    // neighbouring piece: allow the slope change that much tau can bring, there only.
    bool near_break = false;
    for (const ReferencePiece& piece : p.pieces()) {
      near_break |= std::abs(raw / kTauScale - piece.tau_begin) <= std::ldexp(1.0, -30);
    }
    const double ds_slack = near_break ? max_bend * std::ldexp(1.0, -30) : 0.0;
    const double ds_dev =
        std::max(0.0, std::abs(fixed.ds_dtau.raw() / kRateScale - ref.ds_dtau) - ds_slack);
    dev.ds = std::max(dev.ds, ds_dev / (1 + max_rate));
    EXPECT_GE(fixed.ds_dtau.raw(), 0);
  }
  EXPECT_EQ(EvaluateProfile(desc.view(), UnitQ2_30::FromRaw(0)).s.raw(), 0);
  EXPECT_EQ(EvaluateProfile(desc.view(), UnitQ2_30::FromRaw(int32_t{1} << 30)).s.raw(),
            int32_t{1} << 30);
  return dev;
}

std::vector<TablePoint> RandomTable(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 2 + static_cast<int>(rng() % 30);
  std::vector<double> taus, rises;
  for (int i = 0; i < n - 2; ++i) taus.push_back(u(rng));
  std::sort(taus.begin(), taus.end());
  std::vector<TablePoint> points = {{0, 0}};
  double total = 0;
  for (double t : taus) {
    if (t - points.back().tau < 1e-3 || t > 1 - 1e-3) continue;
    total += u(rng) < 0.2 ? 0.0 : u(rng);
    points.push_back({t, total});
  }
  total += u(rng) + 0.01;
  for (auto& pt : points) pt.s /= total;
  points.push_back({1, 1});
  return points;
}

// Random parameters for `type`, including the degenerate ends of each domain now and then.
Profile RandomProfile(ProfileType type, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  auto pair = [&](double& a, double& b) {
    a = u(rng);
    b = u(rng);
    if (a > b) std::swap(a, b);
    const int pick = static_cast<int>(rng() % 8);
    if (pick == 0) a = 0;
    if (pick == 1) b = 1;
    if (pick == 2) b = a;
  };
  auto log_uniform = [&](double lo, double hi) {
    return std::exp(std::log(lo) + u(rng) * (std::log(hi) - std::log(lo)));
  };
  double a = 0, b = 0;
  switch (type) {
    case ProfileType::kConstant:
      return Profile::Constant(1);
    case ProfileType::kEase:
      pair(a, b);
      return Profile::Ease(a, b, 1);
    case ProfileType::kAccel:
      pair(a, b);
      return Profile::Accel(a, b, 1);
    case ProfileType::kTable:
      return Profile::Table(RandomTable(rng), 1);
    case ProfileType::kTrapezoid:
      return Profile::Trapezoid(log_uniform(1e-3, 1e4), log_uniform(1e-2, 1e3),
                                log_uniform(1e-2, 1e5));
    case ProfileType::kScurve:
      return Profile::Scurve(log_uniform(1e-3, 1e4), log_uniform(1e-2, 1e3), log_uniform(1e-2, 1e4),
                             log_uniform(1e-1, 1e6));
  }
  return Profile::Constant(1);
}

class FixedVsDouble : public testing::TestWithParam<ProfileType> {};

TEST_P(FixedVsDouble, WithinTwoToTheMinus24On100000RandomTau) {
  std::mt19937_64 rng(1000 + static_cast<int>(GetParam()));
  // 20 random profiles of this type, 5,000 tau each: 100,000 samples.
  Deviation worst;
  for (int trial = 0; trial < 20; ++trial) {
    const Profile p = RandomProfile(GetParam(), rng);
    const Deviation dev = Compare(p, 5000, rng);
    EXPECT_LE(dev.s, kBound) << "trial " << trial;
    EXPECT_LE(dev.ds, 1e-7) << "trial " << trial;
    worst.s = std::max(worst.s, dev.s);
    worst.ds = std::max(worst.ds, dev.ds);
  }
  RecordProperty("max_s_deviation_log2", std::to_string(std::log2(worst.s)));
  std::printf("  %s: max |s_fixed - s_double| = 2^%.2f, max ds/dtau deviation (relative) = %.2g\n",
              ProfileTypeName(GetParam()), std::log2(worst.s), worst.ds);
}

INSTANTIATE_TEST_SUITE_P(EveryType, FixedVsDouble,
                         testing::Values(ProfileType::kConstant, ProfileType::kEase,
                                         ProfileType::kAccel, ProfileType::kTable,
                                         ProfileType::kTrapezoid, ProfileType::kScurve),
                         [](const testing::TestParamInfo<ProfileType>& info) {
                           return std::string(ProfileTypeName(info.param));
                         });

}  // namespace
}  // namespace glidepath::host
