// SPDX-License-Identifier: MIT
// mesh_parametric(): rows of the (u, v) domain, each sampled along its own length and refined
// by chord error, zipped into a conforming triangulation; seams welded, poles fanned.
#include "frep/mesh/parametric_mesher.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "frep/error.hpp"
#include "frep/field/batch_eval.hpp"
#include "frep/field/tape.hpp"
#include "frep/model/parametric.hpp"
#include "frep/model/transforms.hpp"

namespace frep::mesh {

namespace {

constexpr int kInitialRows = 8;      // rows of the first pass, before refinement
constexpr int kDenseSamples = 64;    // samples per row to measure its length, at least
constexpr int kMaxDense = 1 << 16;   // and at most
constexpr int kMaxPasses = 24;       // refinement passes over rows and over bands
constexpr double kThinShell = 0.45;  // offset at most this times the radius of curvature
// Refinement for chord error stops at edges this fraction of the resolution: a cusp or crease
// of the surface would otherwise be refined without end.
constexpr double kFinest = 1.0 / 16;
// The chord error is measured at the middle parameter along the normal, a first-order proxy
// for the distance to the surface; refining to 90% of the tolerance keeps the true distance
// inside it.
constexpr double kTolMargin = 0.9;

// The parametric node under a chain of transforms, and the chain's matrix.
struct Unwrapped {
  model::Shape node;
  Mat4 matrix = Mat4::Identity();
};

Unwrapped unwrap(const model::Shape& shape) {
  Unwrapped u{shape};
  while (model::is_transform(u.node.kind())) {
    u.matrix = u.matrix * model::transform_matrix(u.node);
    u.node = u.node.child(0);
  }
  return u;
}

// The domain as rows: s along a row, t across rows. Poles are on the t sides only.
struct RowDomain {
  double s0 = 0, s1 = 1, t0 = 0, t1 = 1;
  bool periodic_s = false, periodic_t = false, pole_t0 = false, pole_t1 = false;
  bool swapped = false;  // s = v, t = u
};

// Evaluates r at (s, t) pairs, in the node's coordinates and after the transforms.
class Evaluator {
 public:
  Evaluator(const model::ParametricSurface& surf, const Mat4& m, const RowDomain& d)
      : d_(d), linear_(m.topLeftCorner<3, 3>()), offset_(m.block<3, 1>(0, 3)) {
    for (int a = 0; a < 3; ++a)
      ev_[a] = std::make_unique<field::BatchEvaluator>(field::compile(surf.r[a], true));
  }

  // local[i] = r(s[i], t[i]). Throws Error(Evaluation) at a non-finite value, unless
  // `allow_nan` (pole rows, where a formula may divide by zero), which leaves NaN in place.
  void eval(const std::vector<double>& s, const std::vector<double>& t, std::vector<Vec3>& local,
            bool allow_nan = false) {
    const std::size_t n = s.size();
    u_.resize(n), v_.resize(n), zero_.assign(n, 0.0), out_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      u_[i] = d_.swapped ? t[i] : s[i];
      v_[i] = d_.swapped ? s[i] : t[i];
    }
    local.resize(n);
    for (int a = 0; a < 3; ++a) {
      ev_[a]->eval(u_, v_, zero_, out_);
      for (std::size_t i = 0; i < n; ++i) local[i][a] = out_[i];
    }
    if (allow_nan) return;
    for (std::size_t i = 0; i < n; ++i) {
      if (local[i].allFinite()) continue;
      std::ostringstream msg;
      msg << "mesh_parametric: r(u, v) is not finite at u = " << format_number(u_[i])
          << ", v = " << format_number(v_[i]) << "; valid: finite formulas off the pole sides";
      throw Error(ErrorCode::Evaluation, "r", msg.str());
    }
  }
  Vec3 world(const Vec3& local) const { return linear_ * local + offset_; }

 private:
  RowDomain d_;
  Mat3 linear_;
  Vec3 offset_;
  std::array<std::unique_ptr<field::BatchEvaluator>, 3> ev_;
  std::vector<double> u_, v_, zero_, out_;
};

// One row of constant t: its samples in s (periodic rows leave out s1, which is s0 again).
struct Row {
  double t = 0;
  bool pole = false;
  std::vector<double> s;
  std::vector<Vec3> local;  // r at the samples (a pole row: one point)
};

class Tessellator {
 public:
  Tessellator(const model::ParametricSurface& surf, const Mat4& m, const RowDomain& d,
              const ParametricMeshOptions& o)
      : d_(d), o_(o), ev_(surf, m, d) {}

  // Picks resolution and tolerance from the surface's box when they are not given.
  void set_limits() {
    h_ = o_.resolution;
    if (!(h_ > 0)) {
      std::vector<double> s, t;
      const int n = 33;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          s.push_back(d_.s0 + (d_.s1 - d_.s0) * i / (n - 1));
          t.push_back(d_.t0 + (d_.t1 - d_.t0) * j / (n - 1));
        }
      std::vector<Vec3> p;
      ev_.eval(s, t, p, true);
      Box3 box = Box3::empty();
      for (const Vec3& q : p) {
        if (!q.allFinite()) continue;
        const Vec3 w = ev_.world(q);
        box.lo = box.lo.cwiseMin(w), box.hi = box.hi.cwiseMax(w);
      }
      const double largest = box.is_empty() ? 0.0 : box.size().maxCoeff();
      if (!(largest > 0))
        throw Error(ErrorCode::InvalidParameter, "shape",
                    "mesh_parametric: the surface has no extent; valid: a surface with area");
      h_ = largest / 100;
    }
    tol_ = kTolMargin * (o_.tolerance > 0 ? o_.tolerance : h_ / 100);
  }

  void refine() {
    const int n0 = kInitialRows;
    const int rows = d_.periodic_t ? n0 : n0 + 1;
    for (int k = 0; k < rows; ++k) {
      Row r;
      r.t = d_.t0 + (d_.t1 - d_.t0) * k / n0;
      r.pole = (k == 0 && d_.pole_t0) || (k == n0 && d_.pole_t1);
      rows_.push_back(std::move(r));
    }
    for (int pass = 0; pass < kMaxPasses; ++pass) {
      poll();
      for (Row& r : rows_)
        if (r.s.empty()) sample_row(r);
      check_budget();
      if (!split_bands()) break;
      report(0.1 + 0.7 * (pass + 1) / kMaxPasses);
    }
    for (Row& r : rows_)
      if (r.s.empty()) sample_row(r);
    check_budget();
  }

  // The surface mesh in the node's coordinates, and whether each row's first/last sample and
  // the first/last row are on an open border.
  TriMesh build() {
    TriMesh m;
    first_id_.clear();
    for (const Row& r : rows_) {
      first_id_.push_back(std::uint32_t(m.vertices.size()));
      for (const Vec3& p : r.local) m.vertices.push_back(p);
    }
    const std::size_t n = rows_.size();
    const std::size_t bands = d_.periodic_t ? n : n - 1;
    for (std::size_t k = 0; k < bands; ++k) zip(m, k, (k + 1) % n);
    return m;
  }

  // Indices of the vertices of row k in order along s (periodic: without the wrap).
  std::vector<std::uint32_t> row_ids(std::size_t k) const {
    std::vector<std::uint32_t> ids(rows_[k].local.size());
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = first_id_[k] + std::uint32_t(i);
    return ids;
  }
  std::size_t row_count() const { return rows_.size(); }
  const Evaluator& evaluator() const { return ev_; }

  void report(double f) const {
    if (o_.progress) o_.progress(std::clamp(f, 0.0, 1.0));
  }
  void poll() const {
    if (o_.cancel && o_.cancel->load())
      throw Error(ErrorCode::Cancelled, "mesh_parametric", "mesh_parametric: cancelled");
  }

 private:
  // World-space distance helpers on the node-space samples.
  double chord(const Vec3& a, const Vec3& b) const { return (ev_.world(b) - ev_.world(a)).norm(); }
  // How far the middle of the chord ab is from the surface: the part of (mid - chord middle)
  // along the surface normal n at mid. Along a row near a pole the row itself curves hard
  // while the surface is flat; only the normal part is chord error. A zero n (a degenerate
  // point) falls back to the whole distance.
  double sag(const Vec3& a, const Vec3& b, const Vec3& mid, const Vec3& n) const {
    const Vec3 d = ev_.world(mid) - ev_.world(0.5 * (a + b));
    return n.squaredNorm() > 0 ? std::abs(d.dot(n)) : d.norm();
  }

  // Unit world-space normals ∂r/∂s × ∂r/∂t at (s, t) by central differences (one-sided at an
  // open border); zero where the parametrisation degenerates.
  std::vector<Vec3> normals(const std::vector<double>& s, const std::vector<double>& t) {
    const double ds = 1e-6 * (d_.s1 - d_.s0), dt = 1e-6 * (d_.t1 - d_.t0);
    const std::size_t n = s.size();
    std::vector<double> ps, pt;
    ps.reserve(4 * n), pt.reserve(4 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const double s_lo = d_.periodic_s ? s[i] - ds : std::max(d_.s0, s[i] - ds);
      const double s_hi = d_.periodic_s ? s[i] + ds : std::min(d_.s1, s[i] + ds);
      const double t_lo = d_.periodic_t ? t[i] - dt : std::max(d_.t0, t[i] - dt);
      const double t_hi = d_.periodic_t ? t[i] + dt : std::min(d_.t1, t[i] + dt);
      ps.insert(ps.end(), {s_lo, s_hi, s[i], s[i]});
      pt.insert(pt.end(), {t[i], t[i], t_lo, t_hi});
    }
    std::vector<Vec3> p;
    ev_.eval(ps, pt, p, true);
    std::vector<Vec3> out(n, Vec3::Zero());
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 rs = ev_.world(p[4 * i + 1]) - ev_.world(p[4 * i]);
      const Vec3 rt = ev_.world(p[4 * i + 3]) - ev_.world(p[4 * i + 2]);
      const Vec3 c = rs.cross(rt);
      const double len = c.norm();
      // Relative to the steps: under 1e-9 of |rs| |rt| the two directions are parallel.
      if (std::isfinite(len) && len > 1e-9 * rs.norm() * rt.norm()) out[i] = c / len;
    }
    return out;
  }

  void sample_pole(Row& r) {
    // Every s gives the pole; average a few finite values (a formula may be 0/0 there).
    std::vector<double> s, t;
    for (int i = 0; i < 8; ++i) s.push_back(d_.s0 + (d_.s1 - d_.s0) * i / 8), t.push_back(r.t);
    std::vector<Vec3> p;
    ev_.eval(s, t, p, true);
    Vec3 sum = Vec3::Zero();
    int count = 0;
    for (const Vec3& q : p)
      if (q.allFinite()) sum += q, ++count;
    if (count == 0) {
      throw Error(ErrorCode::Evaluation, "r",
                  "mesh_parametric: r(u, v) is not finite anywhere on the pole side " +
                      std::string(d_.swapped ? "u = " : "v = ") + format_number(r.t) +
                      "; valid: a finite pole point");
    }
    r.s = {d_.s0};
    r.local = {sum / count};
  }

  void sample_row(Row& r) {
    if (r.pole) return sample_pole(r);
    // Measure the row's length on a dense sampling, fine enough for the resolution.
    std::vector<double> s, t;
    std::vector<Vec3> p;
    int n = kDenseSamples;
    double length = 0;
    for (int round = 0; round < 2; ++round) {
      s.resize(std::size_t(n) + 1), t.assign(std::size_t(n) + 1, r.t);
      for (int i = 0; i <= n; ++i) s[std::size_t(i)] = d_.s0 + (d_.s1 - d_.s0) * i / n;
      s.back() = d_.s1;
      ev_.eval(s, t, p);
      length = 0;
      for (int i = 0; i < n; ++i) length += chord(p[std::size_t(i)], p[std::size_t(i) + 1]);
      const double want = 4 * length / h_;
      if (want <= n || n >= kMaxDense) break;
      n = int(std::min<double>(kMaxDense, std::ceil(want)));
    }
    // A row alone over the budget: refuse before sampling it.
    if (2 * length / h_ > double(o_.max_triangles)) budget_error(2 * length / h_);
    // Samples evenly spaced along the length.
    const int min_count = d_.periodic_s ? 3 : 1;
    const int m = std::max(min_count, int(std::ceil(length / h_ - 1e-9)));
    std::vector<double> cum(std::size_t(n) + 1, 0.0);
    for (int i = 0; i < n; ++i)
      cum[std::size_t(i) + 1] =
          cum[std::size_t(i)] + chord(p[std::size_t(i)], p[std::size_t(i) + 1]);
    r.s.clear();
    std::size_t k = 0;
    for (int j = 0; j < m; ++j) {
      const double target = length * j / m;
      while (k + 1 < cum.size() && cum[k + 1] < target) ++k;
      const double span = cum[k + 1] - cum[k];
      const double f = span > 0 ? std::clamp((target - cum[k]) / span, 0.0, 1.0) : 0.0;
      r.s.push_back(j == 0 ? d_.s0 : s[k] + f * (s[k + 1] - s[k]));
    }
    if (!d_.periodic_s) r.s.push_back(d_.s1);
    std::vector<double> tt(r.s.size(), r.t);
    ev_.eval(r.s, tt, r.local);
    refine_row(r);
  }

  // Halves the row intervals whose chord is too long or whose middle strays too far.
  void refine_row(Row& r) {
    for (int round = 0; round < kMaxPasses; ++round) {
      const std::size_t n = r.s.size();
      const std::size_t intervals = d_.periodic_s ? n : n - 1;
      std::vector<double> mid, tt;
      for (std::size_t i = 0; i < intervals; ++i) {
        const double b = i + 1 < n ? r.s[i + 1] : d_.s1;
        mid.push_back(0.5 * (r.s[i] + b));
      }
      tt.assign(mid.size(), r.t);
      std::vector<Vec3> pm;
      ev_.eval(mid, tt, pm);
      const std::vector<Vec3> nm = normals(mid, tt);
      std::vector<double> s2;
      std::vector<Vec3> p2;
      bool split = false;
      for (std::size_t i = 0; i < intervals; ++i) {
        s2.push_back(r.s[i]), p2.push_back(r.local[i]);
        const Vec3& a = r.local[i];
        const Vec3& b = r.local[(i + 1) % n];
        const double c = chord(a, b);
        if (c > h_ * (1 + 1e-9) || (c > kFinest * h_ && sag(a, b, pm[i], nm[i]) > tol_)) {
          s2.push_back(mid[i]), p2.push_back(pm[i]);
          split = true;
        }
      }
      if (!d_.periodic_s) s2.push_back(r.s.back()), p2.push_back(r.local.back());
      r.s = std::move(s2), r.local = std::move(p2);
      if (!split) break;
    }
  }

  // Adds rows where the edges across a band are too long or bend too much; false when none.
  // Length: probed straight across (at both rows' samples and half-way between them), so the
  // zipper's slanted edges do not pull rows closer than the resolution asks. Chord error: at
  // the middle of every edge the zipper will make across the band.
  bool split_bands() {
    const std::size_t n = rows_.size();
    const std::size_t bands = d_.periodic_t ? n : n - 1;
    std::vector<Row> fresh;
    for (std::size_t k = 0; k < bands; ++k) {
      const Row& a = rows_[k];
      const Row& b = rows_[(k + 1) % n];
      const double ta = a.t, tb = k + 1 < n ? b.t : d_.t1, tm = 0.5 * (ta + tb);
      std::vector<double> probe;
      if (!a.pole) probe.insert(probe.end(), a.s.begin(), a.s.end());
      if (!b.pole) probe.insert(probe.end(), b.s.begin(), b.s.end());
      std::sort(probe.begin(), probe.end());
      probe.erase(std::unique(probe.begin(), probe.end()), probe.end());
      const std::size_t np = probe.size();
      for (std::size_t i = 0; i + 1 < np; ++i) probe.push_back(0.5 * (probe[i] + probe[i + 1]));
      if (d_.periodic_s && np > 0) probe.push_back(0.5 * (probe[np - 1] + d_.s1));
      std::vector<double> s, t;
      for (const double q : probe) {
        s.push_back(q), t.push_back(ta);
        s.push_back(q), t.push_back(tb);
      }
      std::vector<Vec3> p;
      ev_.eval(s, t, p, true);
      double longest = 0;
      for (std::size_t i = 0; i < probe.size(); ++i) {
        // A pole row's point comes from the row itself (the formula may be 0/0 there).
        const Vec3 pa = a.pole ? a.local[0] : p[2 * i];
        const Vec3 pb = b.pole ? b.local[0] : p[2 * i + 1];
        if (pa.allFinite() && pb.allFinite()) longest = std::max(longest, chord(pa, pb));
      }
      double worst = 0;
      if (longest <= h_ * (1 + 1e-9) && longest > kFinest * h_) {
        std::vector<double> ms, mt;
        std::vector<std::pair<Vec3, Vec3>> ends;
        for (const Cross& c : zip_walk(k, (k + 1) % n)) {
          // At a pole every s is the pole: the edge runs along the other end's s.
          const double sa = a.pole ? c.sb : c.sa, sb = b.pole ? c.sa : c.sb;
          ms.push_back(0.5 * (sa + sb)), mt.push_back(tm);
          ends.push_back({c.pa, c.pb});
        }
        std::vector<Vec3> pm;
        ev_.eval(ms, mt, pm);  // throws with the place where the middle is not finite
        const std::vector<Vec3> nm = normals(ms, mt);
        for (std::size_t i = 0; i < pm.size(); ++i)
          worst = std::max(worst, sag(ends[i].first, ends[i].second, pm[i], nm[i]));
      }
      int pieces = 1;
      if (longest > h_ * (1 + 1e-9)) {
        pieces = int(std::min(1024.0, std::ceil(longest / h_ - 1e-9)));
      } else if (worst > tol_) {
        pieces = 2;
      }
      for (int j = 1; j < pieces; ++j) {
        Row r;
        r.t = ta + (tb - ta) * j / pieces;
        fresh.push_back(std::move(r));
      }
    }
    if (fresh.empty()) return false;
    for (Row& r : fresh) rows_.push_back(std::move(r));
    std::sort(rows_.begin(), rows_.end(), [](const Row& x, const Row& y) { return x.t < y.t; });
    return true;
  }

  void check_budget() const {
    double estimate = 0;
    for (const Row& r : rows_) estimate += 2.0 * double(std::max<std::size_t>(1, r.s.size()));
    if (estimate > double(o_.max_triangles)) budget_error(estimate);
  }
  [[noreturn]] void budget_error(double estimate) const {
    std::ostringstream msg;
    msg << "mesh_parametric: resolution " << format_number(h_) << " and tolerance "
        << format_number(tol_ / kTolMargin) << " need more than "
        << format_number(std::round(estimate))
        << " triangles, over max_triangles = " << o_.max_triangles
        << "; valid: a coarser resolution or tolerance";
    throw Error(ErrorCode::InvalidParameter, "resolution", msg.str());
  }

  // One sample of a row as the zipper sees it; periodic rows end with the seam sample (s1),
  // which is their first sample again, a pole row is one sample.
  struct Item {
    double s;
    std::size_t index;  // into the row's samples
  };
  std::vector<Item> items(std::size_t k) const {
    const Row& r = rows_[k];
    if (r.pole) return {{d_.s0, 0}};
    std::vector<Item> out;
    for (std::size_t i = 0; i < r.s.size(); ++i) out.push_back({r.s[i], i});
    if (d_.periodic_s) out.push_back({d_.s1, 0});  // the seam, welded
    return out;
  }
  // One edge across a band: a sample of the lower row and one of the upper, with their s and
  // points; `advanced_a` says which row the step to it moved along (not set for the first).
  struct Cross {
    std::size_t ia, ib;
    double sa, sb;
    Vec3 pa, pb;
    bool advanced_a;
  };
  // Merges the two rows' samples in s order, so no triangle folds in the parameter plane; the
  // edges across the band in the order the zipper makes them. Triangle k joins cross edges
  // k and k + 1.
  std::vector<Cross> zip_walk(std::size_t lower, std::size_t upper) const {
    const std::vector<Item> A = items(lower), B = items(upper);
    const Row &ra = rows_[lower], &rb = rows_[upper];
    std::vector<Cross> out;
    std::size_t i = 0, j = 0;
    const auto cross = [&](bool advanced_a) {
      out.push_back({A[i].index, B[j].index, A[i].s, B[j].s, ra.local[A[i].index],
                     rb.local[B[j].index], advanced_a});
    };
    cross(false);
    while (i + 1 < A.size() || j + 1 < B.size()) {
      bool advance_a;
      if (i + 1 == A.size()) {
        advance_a = false;
      } else if (j + 1 == B.size()) {
        advance_a = true;
      } else {
        const double sa = A[i + 1].s, sb = B[j + 1].s;
        const double eps = 1e-12 * (d_.s1 - d_.s0);
        if (sa < sb - eps) {
          advance_a = true;
        } else if (sb < sa - eps) {
          advance_a = false;
        } else {  // the same s: the shorter diagonal
          advance_a = (ra.local[A[i + 1].index] - rb.local[B[j].index]).squaredNorm() <
                      (ra.local[A[i].index] - rb.local[B[j + 1].index]).squaredNorm();
        }
      }
      advance_a ? ++i : ++j;
      cross(advance_a);
    }
    return out;
  }

  // The band's triangles, counter-clockwise in the (s, t) plane (s right, t up).
  void zip(TriMesh& m, std::size_t lower, std::size_t upper) const {
    const std::vector<Cross> w = zip_walk(lower, upper);
    const std::uint32_t fa = first_id_[lower], fb = first_id_[upper];
    for (std::size_t k = 1; k < w.size(); ++k) {
      const std::uint32_t a0 = fa + std::uint32_t(w[k - 1].ia),
                          b0 = fb + std::uint32_t(w[k - 1].ib);
      const std::uint32_t a1 = fa + std::uint32_t(w[k].ia), b1 = fb + std::uint32_t(w[k].ib);
      if (w[k].advanced_a) {
        m.triangles.push_back({a0, a1, b0});
      } else {
        m.triangles.push_back({a0, b1, b0});
      }
    }
  }

  RowDomain d_;
  const ParametricMeshOptions& o_;
  Evaluator ev_;
  double h_ = 1, tol_ = 0.01;
  std::vector<Row> rows_;
  std::vector<std::uint32_t> first_id_;
};

// Area-weighted vertex normals of a mesh (zero where the triangles cancel).
std::vector<Vec3> vertex_normals(const TriMesh& m) {
  std::vector<Vec3> n(m.vertices.size(), Vec3::Zero());
  for (const Triangle& t : m.triangles) {
    const Vec3 c = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    for (const std::uint32_t v : t) n[v] += c;
  }
  for (Vec3& v : n) {
    const double len = v.norm();
    v = len > 0 ? Vec3(v / len) : Vec3::Zero();
  }
  return n;
}

// Offsets the surface by thickness / 2 both ways (less where it curves tighter), reverses the
// inner sheet and joins the sheets along every border edge with a strip of two triangles.
TriMesh thicken(const TriMesh& s, double thickness) {
  const std::size_t nv = s.vertices.size();
  const std::vector<Vec3> n = vertex_normals(s);
  // Radius of the circle through each neighbour tangent at the vertex: the tightest one
  // bounds how far the sheet may move before it folds.
  std::vector<double> offset(nv, 0.5 * thickness);
  for (const Triangle& t : s.triangles) {
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = t[i], b = t[(i + 1) % 3];
      const Vec3 e = s.vertices[b] - s.vertices[a];
      const double e2 = e.squaredNorm();
      for (const auto& [v, w] : {std::pair{a, e}, std::pair{b, Vec3(-e)}}) {
        const double bend = std::abs(n[v].dot(w));
        if (bend > 0) offset[v] = std::min(offset[v], kThinShell * e2 / (2 * bend));
      }
    }
  }
  TriMesh out;
  out.vertices.resize(2 * nv);
  for (std::size_t v = 0; v < nv; ++v) {
    out.vertices[v] = s.vertices[v] + offset[v] * n[v];
    out.vertices[nv + v] = s.vertices[v] - offset[v] * n[v];
  }
  const std::uint32_t k = std::uint32_t(nv);
  for (const Triangle& t : s.triangles) {
    out.triangles.push_back(t);
    out.triangles.push_back({t[0] + k, t[2] + k, t[1] + k});
  }
  // Border edges: directed edges whose reverse is in no triangle.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> directed;
  for (const Triangle& t : s.triangles)
    for (int i = 0; i < 3; ++i) directed.push_back({t[i], t[(i + 1) % 3]});
  std::sort(directed.begin(), directed.end());
  for (const auto& [a, b] : directed) {
    if (std::binary_search(directed.begin(), directed.end(), std::pair{b, a})) continue;
    const std::uint32_t A = std::uint32_t(a), B = std::uint32_t(b);
    out.triangles.push_back({B, A, A + k});
    out.triangles.push_back({B, A + k, B + k});
  }
  return out;
}

// Flat fan caps on the open rims of the paper's cylinder and cone (their solids are capped).
void cap_rims(TriMesh& m, const Tessellator& tess, const RowDomain& d) {
  const auto cap = [&](std::size_t row, bool lower) {
    const std::vector<std::uint32_t> ids = tess.row_ids(row);
    Vec3 c = Vec3::Zero();
    for (const std::uint32_t v : ids) c += m.vertices[v];
    const std::uint32_t centre = std::uint32_t(m.vertices.size());
    m.vertices.push_back(c / double(ids.size()));
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const std::uint32_t a = ids[i], b = ids[(i + 1) % ids.size()];
      // The band next to a lower rim uses a -> b, next to an upper rim b -> a.
      m.triangles.push_back(lower ? Triangle{b, a, centre} : Triangle{a, b, centre});
    }
  };
  if (!d.periodic_t && !d.pole_t0) cap(0, true);
  if (!d.periodic_t && !d.pole_t1) cap(tess.row_count() - 1, false);
}

void flip_all(TriMesh& m) {
  for (Triangle& t : m.triangles) std::swap(t[1], t[2]);
}

}  // namespace

bool is_parametric_chain(const model::Shape& shape) {
  return model::is_parametric(unwrap(shape).node.kind());
}

bool prefers_direct_tessellation(const model::Shape& shape) {
  const model::Shape node = unwrap(shape).node;
  if (!model::is_parametric(node.kind())) return false;
  const model::ParametricDomain d = model::parametric_surface(node).domain;
  const bool capped = node.kind() == model::NodeKind::ParametricCylinder ||
                      node.kind() == model::NodeKind::ParametricCone;
  const bool poles_u = d.pole_u0 || d.pole_u1, poles_v = d.pole_v0 || d.pole_v1;
  return d.thickness <= 0 && (d.closed() || capped) && !(poles_u && poles_v);
}

TriMesh mesh_parametric(const model::Shape& shape, const ParametricMeshOptions& options) {
  const Unwrapped w = unwrap(shape);
  if (!model::is_parametric(w.node.kind())) {
    throw Error(ErrorCode::InvalidParameter, "shape",
                "mesh_parametric: " + std::string(w.node.kind_name()) +
                    " is not a parametric surface; valid: a parametric node under transforms");
  }
  require(!std::isnan(options.resolution) && !std::isinf(options.resolution), "mesh_parametric",
          "resolution", options.resolution, "a finite number of mm (<= 0 picks one)");
  require(!std::isnan(options.tolerance) && !std::isinf(options.tolerance), "mesh_parametric",
          "tolerance", options.tolerance, "a finite number of mm (<= 0 picks one)");
  require(options.max_triangles > 0, "mesh_parametric", "max_triangles",
          double(options.max_triangles), "max_triangles > 0");
  const model::ParametricSurface surf = model::parametric_surface(w.node);
  const model::ParametricDomain& pd = surf.domain;
  const bool poles_u = pd.pole_u0 || pd.pole_u1, poles_v = pd.pole_v0 || pd.pole_v1;
  if (poles_u && poles_v) {
    throw Error(ErrorCode::Unsupported, "domain",
                "mesh_parametric: poles on both the u and the v sides are not supported; valid: "
                "poles on one parameter's sides only");
  }
  const std::string name(w.node.kind_name());
  const bool capped = w.node.kind() == model::NodeKind::ParametricCylinder ||
                      w.node.kind() == model::NodeKind::ParametricCone;
  if (!pd.closed() && pd.thickness <= 0 && !capped) {
    throw Error(ErrorCode::InvalidParameter, "thickness",
                "mesh_parametric: " + name +
                    " is an open surface and thickness = " + format_number(pd.thickness) +
                    " makes no solid; valid: thickness > 0 mm (the shell's wall)");
  }
  RowDomain d;
  // Rows run along the periodic direction when there is one, so open rims are whole rows;
  // poles must be on the t sides.
  d.swapped = poles_u || (!poles_v && pd.periodic_v && !pd.periodic_u);
  if (!d.swapped) {
    d.s0 = pd.u0, d.s1 = pd.u1, d.t0 = pd.v0, d.t1 = pd.v1;
    d.periodic_s = pd.periodic_u, d.periodic_t = pd.periodic_v;
    d.pole_t0 = pd.pole_v0, d.pole_t1 = pd.pole_v1;
  } else {
    d.s0 = pd.v0, d.s1 = pd.v1, d.t0 = pd.u0, d.t1 = pd.u1;
    d.periodic_s = pd.periodic_v, d.periodic_t = pd.periodic_u;
    d.pole_t0 = pd.pole_u0, d.pole_t1 = pd.pole_u1;
  }
  if (d.periodic_t) d.pole_t0 = d.pole_t1 = false;  // a welded side is no pole

  Tessellator tess(surf, w.matrix, d, options);
  tess.report(0.0);
  tess.set_limits();
  tess.refine();
  TriMesh m = tess.build();
  tess.report(0.85);
  if (pd.thickness > 0) {
    m = thicken(m, pd.thickness);
  } else if (!pd.closed()) {
    if (!d.periodic_s) {
      throw Error(ErrorCode::Unsupported, "shape",
                  "mesh_parametric: " + name + " has an open rim that is not a closed loop");
    }
    cap_rims(m, tess, d);
  }
  for (Vec3& p : m.vertices) p = tess.evaluator().world(p);
  if (signed_volume(m) < 0) flip_all(m);
  tess.report(1.0);
  return m;
}

}  // namespace frep::mesh
