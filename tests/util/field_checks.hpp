// SPDX-License-Identifier: MIT
// Shared test helpers: seeded random points and boxes, finite differences, ray bisection, errors.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <initializer_list>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "frep/error.hpp"
#include "frep/field.hpp"
#include "frep/geometry.hpp"
#include "frep/model.hpp"

namespace frep::test {

/// The one seed of every randomised test, so a failure replays exactly.
inline constexpr unsigned kSeed = 20110423u;

/// A scalar field as a plain function of a point.
using ScalarField = std::function<double(const Vec3&)>;

/// Seeded random numbers, points, directions and boxes (std::mt19937).
class Random {
 public:
  explicit Random(unsigned seed = kSeed) : gen_(seed) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(gen_);
  }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen_); }
  /// 10^uniform(log10 lo, log10 hi): sizes spread evenly over the orders of magnitude.
  double log_uniform(double lo, double hi) {
    return std::pow(10.0, uniform(std::log10(lo), std::log10(hi)));
  }

  Vec3 point(const Box3& region) {
    return {uniform(region.lo.x(), region.hi.x()), uniform(region.lo.y(), region.hi.y()),
            uniform(region.lo.z(), region.hi.z())};
  }

  Vec3 unit_vector() {
    std::normal_distribution<double> n(0.0, 1.0);
    for (;;) {
      Vec3 v(n(gen_), n(gen_), n(gen_));
      if (v.norm() > 1e-6) return v.normalized();
    }
  }

  /// A box centred at `centre` whose sides are drawn log-uniformly from [min_size, max_size].
  Box3 box_around(const Vec3& centre, double min_size, double max_size) {
    Vec3 half;
    for (int i = 0; i < 3; ++i) half[i] = 0.5 * log_uniform(min_size, max_size);
    return {centre - half, centre + half};
  }

  /// A box with its centre anywhere in `region` and sides from [min_size, max_size].
  Box3 box(const Box3& region, double min_size, double max_size) {
    return box_around(point(region), min_size, max_size);
  }

  std::mt19937& engine() { return gen_; }

 private:
  std::mt19937 gen_;
};

/// The cube [-h, h]^3.
inline Box3 cube_region(double h) {
  return {Vec3::Constant(-h), Vec3::Constant(h)};
}

/// The eight corners, the centre and `extra` random points of a (finite) box.
inline std::vector<Vec3> sample_box(const Box3& b, Random& rng, int extra) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 8; ++i)
    pts.emplace_back(i & 1 ? b.hi.x() : b.lo.x(), i & 2 ? b.hi.y() : b.lo.y(),
                     i & 4 ? b.hi.z() : b.lo.z());
  pts.push_back(b.center());
  for (int i = 0; i < extra; ++i) pts.push_back(rng.point(b));
  return pts;
}

/// All four evaluators of one compiled shape, for tests that need several modes.
struct Field {
  explicit Field(const model::Shape& s, const field::CompileOptions& options = {})
      : tape(field::compile(s, options)),
        point(tape),
        batch(tape),
        interval(tape),
        gradient(tape) {}
  explicit Field(std::shared_ptr<const field::Tape> t)
      : tape(std::move(t)), point(tape), batch(tape), interval(tape), gradient(tape) {}

  double operator()(const Vec3& p) { return point.eval(p); }
  double operator()(double x, double y, double z) { return point.eval(Vec3(x, y, z)); }
  /// The point evaluator as a ScalarField (valid while this Field lives).
  ScalarField fn() {
    return [this](const Vec3& p) { return point.eval(p); };
  }

  std::shared_ptr<const field::Tape> tape;
  field::PointEvaluator point;
  field::BatchEvaluator batch;
  field::IntervalEvaluator interval;
  field::GradientEvaluator gradient;
};

/// Central finite differences of `f` at p with step h.
inline Vec3 fd_gradient(const ScalarField& f, const Vec3& p, double h) {
  Vec3 g;
  for (int i = 0; i < 3; ++i) {
    Vec3 a = p, b = p;
    a[i] += h;
    b[i] -= h;
    g[i] = (f(a) - f(b)) / (2 * h);
  }
  return g;
}

/// The central-difference gradient at p when f is smooth there (two step sizes agree and the
/// field has no large jump); nullopt-like `false` near a kink or a discontinuity.
inline bool smooth_fd_gradient(const ScalarField& f, const Vec3& p, Vec3& out) {
  const Vec3 g1 = fd_gradient(f, p, 1e-4);
  const Vec3 g2 = fd_gradient(f, p, 1e-5);
  const Vec3 g3 = fd_gradient(f, p, 1e-3);
  if (!g1.allFinite() || !g2.allFinite() || !g3.allFinite()) return false;
  const double scale = 1.0 + g2.norm();
  if ((g1 - g2).norm() > 1e-6 * scale || (g3 - g2).norm() > 1e-4 * scale) return false;
  out = g2;
  return true;
}

/// Bisection of f on the segment a-b, whose ends have opposite signs: the crossing point.
inline Vec3 bisect_segment(const ScalarField& f, Vec3 a, Vec3 b, int iterations = 200) {
  double fa = f(a);
  for (int i = 0; i < iterations; ++i) {
    const Vec3 m = 0.5 * (a + b);
    if (m == a || m == b) break;
    const double fm = f(m);
    if ((fm < 0) == (fa < 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

/// Bisection along the ray origin + t dir for t in [t0, t1] (f changes sign between them):
/// the parameter t of the crossing.
inline double bisect_ray(const ScalarField& f, const Vec3& origin, const Vec3& dir, double t0,
                         double t1, int iterations = 200) {
  double f0 = f(origin + t0 * dir);
  for (int i = 0; i < iterations; ++i) {
    const double tm = 0.5 * (t0 + t1);
    if (tm == t0 || tm == t1) break;
    const double fm = f(origin + tm * dir);
    if ((fm < 0) == (f0 < 0)) {
      t0 = tm;
      f0 = fm;
    } else {
      t1 = tm;
    }
  }
  return 0.5 * (t0 + t1);
}

/// Up to `count` points on the zero set of f in `region`, each found by bisection between a
/// random inside and a random outside point.
inline std::vector<Vec3> surface_points(const ScalarField& f, const Box3& region, Random& rng,
                                        int count, int tries = 4000) {
  std::vector<Vec3> inside, outside, out;
  for (int i = 0; i < tries && (inside.size() < 64 || outside.size() < 64); ++i) {
    const Vec3 p = rng.point(region);
    const double v = f(p);
    if (v < 0) inside.push_back(p);
    if (v > 0) outside.push_back(p);
  }
  if (inside.empty() || outside.empty()) return out;
  for (int i = 0; i < count; ++i) {
    const Vec3& a = inside[static_cast<std::size_t>(rng.integer(0, int(inside.size()) - 1))];
    const Vec3& b = outside[static_cast<std::size_t>(rng.integer(0, int(outside.size()) - 1))];
    out.push_back(bisect_segment(f, a, b));
  }
  return out;
}

/// Checks that `build()` throws frep::Error with code InvalidParameter whose message names one
/// of `names` with the value `value` as "<name> = <value>" (the form of throw_out_of_range) and
/// states a valid range.
template <class Build>
::testing::AssertionResult rejects_parameter(Build&& build,
                                             std::initializer_list<std::string_view> names,
                                             double value) {
  const std::string shown = format_number(value);
  try {
    build();
  } catch (const Error& e) {
    const std::string what = e.what();
    if (e.code() != ErrorCode::InvalidParameter)
      return ::testing::AssertionFailure() << "wrong error code; message: " << what;
    bool named = false;
    for (auto n : names) named = named || what.find(std::string(n) + " = " + shown) != what.npos;
    if (!named)
      return ::testing::AssertionFailure()
             << "message does not contain '<name> = " << shown << "': " << what;
    if (what.find("valid") == what.npos)
      return ::testing::AssertionFailure() << "message gives no valid range: " << what;
    return ::testing::AssertionSuccess() << what;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw a non-frep exception: " << e.what();
  }
  return ::testing::AssertionFailure() << "did not throw (expected rejection of " << shown << ")";
}

/// Checks that `build()` throws frep::Error(InvalidParameter) whose message contains every one of
/// `words` (for parameters whose value is not one number: vectors, matrices).
template <class Build>
::testing::AssertionResult rejects_with_words(Build&& build,
                                              std::initializer_list<std::string_view> words) {
  try {
    build();
  } catch (const Error& e) {
    const std::string what = e.what();
    if (e.code() != ErrorCode::InvalidParameter)
      return ::testing::AssertionFailure() << "wrong error code; message: " << what;
    for (auto w : words)
      if (what.find(w) == what.npos)
        return ::testing::AssertionFailure() << "message lacks '" << w << "': " << what;
    return ::testing::AssertionSuccess() << what;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw a non-frep exception: " << e.what();
  }
  return ::testing::AssertionFailure() << "did not throw";
}

/// |a - b| <= tol * max(1, |a|, |b|).
inline bool close_rel(double a, double b, double tol) {
  return std::abs(a - b) <= tol * std::max({1.0, std::abs(a), std::abs(b)});
}

/// The sign class of v: -1, 0 or +1.
inline int sign_of(double v) {
  return (v > 0) - (v < 0);
}

inline std::string str(const Vec3& p) {
  std::ostringstream s;
  s.precision(17);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

inline std::string str(const Box3& b) {
  return str(b.lo) + ".." + str(b.hi);
}

}  // namespace frep::test
