#include <gtest/gtest.h>

#include <cmath>

#include "fluidbed/closures/drag.hpp"
#include "fluidbed/closures/lift.hpp"
#include "fluidbed/core/shape.hpp"

namespace fluidbed {
namespace {

using namespace closures;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

Spherocylinder paper() { return Spherocylinder::from_length_width(0.012, 0.003, 1297.0); }

// MODEL.md section 4 check values. They are printed with 5 decimals, so a value matches when it is
// within 1e-5 relative or rounds to the printed digits (the latter decides for values below 0.5,
// e.g. 0.17362, where 5 decimals carry less than 1e-5 relative precision).
TEST(Closures, DiFeliceChiMatchesCheckValues) {
  const double re[] = {1, 10, 100, 688, 2000};
  const double chi[] = {3.48898, 3.12638, 3.12638, 3.43429, 3.57160};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(di_felice_chi(re[k]) / chi[k], 1.0, 1e-5) << re[k];
}

struct CheckRow {
  double re, alpha_deg, cd, cl_zastawny, cl_hoerner;
};
const CheckRow kRows[] = {{1, 0, 26.52212, 0, 0},           {1, 45, 31.36607, 1.16084, 11.08958},
                          {10, 30, 4.43818, 0.69871, 0.96089}, {100, 60, 1.68544, 0.58182, 0.63204},
                          {688, 45, 1.07753, 0.58244, 0.38096}, {688, 90, 1.35155, 0, 0},
                          {2000, 30, 0.80190, 0.50566, 0.17362}};

void expect_relative(double value, double expected, double tol, const CheckRow& r, const char* what) {
  if (expected == 0.0) {
    EXPECT_NEAR(value, 0.0, 1e-10) << what << " Re=" << r.re << " alpha=" << r.alpha_deg;
  } else {
    EXPECT_LE(std::abs(value - expected), std::max(tol * std::abs(expected), 0.5e-5 * (1 + 1e-9)))
        << what << " Re=" << r.re << " alpha=" << r.alpha_deg << ": " << value;
  }
}

TEST(Closures, DragAndLiftCoefficientsMatchCheckValues) {
  const Spherocylinder s = paper();
  for (const CheckRow& r : kRows) {
    const double alpha = r.alpha_deg * kDeg;
    const double cd = hoelzer_sommerfeld_drag_coefficient(r.re, s.sphericity(), s.crosswise_sphericity(alpha));
    expect_relative(cd, r.cd, 1e-5, r, "C_D");
    expect_relative(zastawny_lift_coefficient(r.re, alpha, kZastawnyAspectRatio4), r.cl_zastawny, 1e-5, r, "C_L zastawny");
    expect_relative(hoerner_lift_coefficient(cd, alpha), r.cl_hoerner, 1e-5, r, "C_L hoerner");
  }
}

TEST(Closures, SphereDragIsTheStandardCurve) {
  // Phi = Phi_perp = 1: C_D = 24/Re + 3/sqrt(Re) + 0.42, within the spread of the standard curve.
  EXPECT_NEAR(hoelzer_sommerfeld_drag_coefficient(0.01, 1, 1), 2400 + 30 + 0.42, 1e-9);
  EXPECT_NEAR(hoelzer_sommerfeld_drag_coefficient(100, 1, 1), 0.24 + 0.3 + 0.42, 1e-12);
}

TEST(Closures, LiftDirectionIsNormalToSlipInTheAxisPlane) {
  const Vec3 slip(0, 0, 2.0);
  const Vec3 axis = Vec3(1, 0, 1).normalized();  // 45 deg, tilted towards +x
  const Vec3 d = lift_direction(axis, slip);
  EXPECT_NEAR(d.norm(), 1.0, 1e-15);
  EXPECT_NEAR(d.dot(slip), 0.0, 1e-15);
  EXPECT_NEAR(d.dot(axis.cross(slip)), 0.0, 1e-15);
  // sign(u.v) ((u x v) x v): for u = (1,0,1)/sqrt2, v = 2 z, (u x v) x v = -4/sqrt2 x, so -x.
  EXPECT_NEAR(d.x(), -1.0, 1e-15);
  // Flipping the axis (same rod) gives the same lift.
  EXPECT_TRUE(lift_direction(-axis, slip).isApprox(d));
}

TEST(Closures, LiftVanishesWhereItsDirectionIsUndefined) {
  EXPECT_EQ(lift_direction(Vec3::UnitZ(), Vec3(0, 0, 1)), Vec3::Zero());   // parallel
  EXPECT_EQ(lift_direction(Vec3::UnitX(), Vec3(0, 0, 1)), Vec3::Zero());   // perpendicular
  EXPECT_EQ(lift_direction(Vec3::UnitX(), Vec3::Zero()), Vec3::Zero());    // no slip
  EXPECT_EQ(zastawny_lift_coefficient(100, 0.0, kZastawnyAspectRatio4), 0.0);
  EXPECT_EQ(zastawny_lift_coefficient(100, 90 * kDeg, kZastawnyAspectRatio4), 0.0);
  EXPECT_EQ(hoerner_lift_coefficient(1.0, 90 * kDeg), 0.0);
}

TEST(Closures, VoidageFactorUsesTheNamedExponent) {
  const double eps = 0.5, re = 100;
  EXPECT_NEAR(di_felice_voidage_factor(eps, re, kDiFeliceExponentOffsetPaper), std::pow(eps, 1 - di_felice_chi(re)), 1e-15);
  EXPECT_NEAR(di_felice_voidage_factor(eps, re, kDiFeliceExponentOffsetCfdem), std::pow(eps, 2 - di_felice_chi(re)), 1e-15);
  EXPECT_EQ(di_felice_voidage_factor(1.0, re, 1.0), 1.0);
}

}  // namespace
}  // namespace fluidbed
