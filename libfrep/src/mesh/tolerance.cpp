// SPDX-License-Identifier: MIT
// mesh_to_tolerance(): a certified uniform mesh at a cell found by measuring its deviation on
// the field (the error of a mesh whose vertices lie on the surface falls with the square of the
// cell), then field-bounded decimation. The measure is |F| / |grad F|, the first-order distance,
// which is the distance itself for the primitives and the booleans' creases.
#include "frep/mesh/tolerance.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "float_rounding.hpp"
#include "frep/error.hpp"
#include "frep/field/bounds.hpp"
#include "frep/field/local_gradient_eval.hpp"
#include "frep/field/tape.hpp"
#include "frep/mesh/decimate.hpp"
#include "frep/mesh/validate.hpp"
#include "memory_refusal.hpp"
#include "parallel_for.hpp"
#include "sharpen_repair.hpp"
#include "triangle_samples.hpp"
#include "volume_balance.hpp"

namespace frep::mesh {

namespace {

// Share of the tolerance the certified mesh may use; decimation spends the rest.
constexpr double kUniformShare = 0.75;
// Uniform meshes tried (the second at most 2x finer than the first).
constexpr int kMaxPasses = 2;
// A mesh with fewer triangles than this fraction over the share strays only locally.
constexpr double kLocalFraction = 0.03;
// Coarsest cell, as a fraction of the model's largest side: coarser grids start to miss
// features whatever the tolerance.
constexpr double kCoarsestCell = 1.0 / 40;
// Halvings of the first cell for features it samples in some places and not in others.
constexpr int kFeatureHalvings = 3;
// Volume change from a cell to its half beyond which features were missed: this share of the
// volume, or half of area x tolerance when more (what the sag of the meshes may account for).
constexpr double kFeatureVolumeShare = 0.006;
// Halvings of the first cell tried for a part thinner than it everywhere.
constexpr int kThinRetries = 3;
// Decimations tried, each within half the bound of the last, before the certified mesh is kept.
constexpr int kDecimationAttempts = 3;
// The certified mesh's measure (1/6 of the edges, 25 points a triangle) is finer than the
// lattice each collapse is checked on (quarters), so what it reports is not only what the
// guard saw. The output's (1/10, 63 points; the output is small) holds the fifths and halves
// too: a triangle from a crease to a curved face, as repairs make, can peak between sixths.
constexpr int kMeasureLattice = 6;
constexpr int kOutputLattice = 10;
// Triangles per chunk of the parallel measure.
constexpr std::size_t kChunk = 2048;

// The cell of the specialised tapes that evaluate a mesh's samples.
double local_cell(const TriMesh& m) {
  return field::LocalGradientEvaluator::cell_for(bounding_box(m));
}

// Distance of a point to the surface by the field, or to the faces of the clip region for a
// point on a cap of the clipped solid.
class FieldDistance {
 public:
  FieldDistance(std::shared_ptr<const field::Tape> tape, const Box3& region, double cell)
      : eval_(std::move(tape), cell), region_(region) {}
  double operator()(const Vec3& p) {
    const field::ValueGradient vg = eval_.eval(p);
    const double g = vg.gradient.norm();
    double d = g > 0 ? std::abs(vg.value) / g : (vg.value == 0 ? 0.0 : HUGE_VAL);
    if (!region_.is_empty()) {
      for (int i = 0; i < 3; ++i)
        d = std::min({d, std::abs(p[i] - region_.lo[i]), std::abs(region_.hi[i] - p[i])});
    }
    return std::isnan(d) ? HUGE_VAL : d;
  }

 private:
  field::LocalGradientEvaluator eval_;
  Box3 region_;
};

unsigned thread_count(int threads) {
  return threads > 0 ? unsigned(threads) : std::max(1u, std::thread::hardware_concurrency());
}

// The largest deviation of the mesh's vertices and triangle samples, and how many triangles
// have a sample further than `over`.
struct Deviation {
  double max = 0;
  std::size_t triangles_over = 0;
  std::vector<std::uint32_t> over;   // those triangles, when asked for
  std::vector<double> per_triangle;  // each triangle's largest, when asked for
};

// The deviation of `m`'s triangles, or of those listed in `subset` only (per_triangle then has
// an entry for every triangle, set for those).
Deviation measure(const std::shared_ptr<const field::Tape>& tape, const TriMesh& m,
                  const Box3& region, unsigned threads, const std::atomic<bool>* cancel,
                  double over = HUGE_VAL, bool list_over = false, int lattice = kMeasureLattice,
                  bool keep_per_triangle = false,
                  const std::vector<std::uint32_t>* subset = nullptr) {
  const std::size_t count = subset ? subset->size() : m.triangles.size();
  const std::size_t chunks = (count + kChunk - 1) / kChunk;
  threads = unsigned(std::clamp<std::size_t>(chunks, 1, threads));
  std::vector<FieldDistance> distance;
  const double cell = local_cell(m);
  for (unsigned t = 0; t < threads; ++t) distance.emplace_back(tape, region, cell);
  std::vector<Deviation> part(threads);
  std::vector<double> per_triangle(keep_per_triangle ? m.triangles.size() : 0);
  std::atomic<bool> stop{false};
  const detail::CancelFlag flag{cancel, "mesh_to_tolerance"};
  detail::parallel_for(
      threads, chunks, stop, flag,
      [&](unsigned t, std::size_t c) {
        const std::size_t end = std::min(count, (c + 1) * kChunk);
        Deviation& d = part[t];
        for (std::size_t n = c * kChunk; n < end; ++n) {
          const std::size_t i = subset ? (*subset)[n] : n;
          const Triangle& tri = m.triangles[i];
          const Vec3 &a = m.vertices[tri[0]], &b = m.vertices[tri[1]], &e = m.vertices[tri[2]];
          // The first corner only: in a closed mesh every vertex is some triangle's first.
          double w = distance[t](a);
          detail::for_each_triangle_sample(
              a, b, e, [&](const Vec3& q) { w = std::max(w, distance[t](q)); }, lattice);
          d.max = std::max(d.max, w);
          d.triangles_over += w > over;
          if (list_over && w > over) d.over.push_back(std::uint32_t(i));
          if (keep_per_triangle) per_triangle[i] = w;
        }
      },
      [](std::size_t) {});
  Deviation all;
  for (const Deviation& d : part) {
    all.max = std::max(all.max, d.max);
    all.triangles_over += d.triangles_over;
    all.over.insert(all.over.end(), d.over.begin(), d.over.end());
  }
  std::sort(all.over.begin(), all.over.end());
  all.per_triangle = std::move(per_triangle);
  return all;
}

// measure() of `edited`, a local edit of `before` whose triangles were measured as `was` (with
// per_triangle): a triangle with the same corners in the same order, none of them moved, keeps
// its value; only the others are sampled again (a crease repair changes a few per cent).
Deviation measure_edit(const std::shared_ptr<const field::Tape>& tape, const TriMesh& before,
                       const Deviation& was, const TriMesh& edited, const Box3& region,
                       unsigned threads, const std::atomic<bool>* cancel, double over) {
  const auto key = [](const Triangle& t) { return std::array<std::uint32_t, 3>{t[0], t[1], t[2]}; };
  struct KeyHash {
    std::size_t operator()(const std::array<std::uint32_t, 3>& k) const {
      return std::hash<std::uint64_t>()((std::uint64_t(k[0]) << 32 | k[1]) ^
                                        (std::uint64_t(k[2]) * 0x9E3779B97F4A7C15ull));
    }
  };
  std::unordered_map<std::array<std::uint32_t, 3>, std::uint32_t, KeyHash> old;
  old.reserve(before.triangles.size());
  for (std::size_t i = 0; i < before.triangles.size(); ++i)
    old.emplace(key(before.triangles[i]), std::uint32_t(i));
  const auto kept_vertex = [&](std::uint32_t v) {
    return v < before.vertices.size() && before.vertices[v] == edited.vertices[v];
  };
  std::vector<std::uint32_t> changed;
  std::vector<double> value(edited.triangles.size(), 0.0);
  for (std::size_t i = 0; i < edited.triangles.size(); ++i) {
    const Triangle& t = edited.triangles[i];
    const auto it = old.find(key(t));
    if (it != old.end() && kept_vertex(t[0]) && kept_vertex(t[1]) && kept_vertex(t[2]))
      value[i] = was.per_triangle[it->second];
    else
      changed.push_back(std::uint32_t(i));
  }
  Deviation d =
      measure(tape, edited, region, threads, cancel, over, false, kMeasureLattice, true, &changed);
  for (const std::uint32_t i : changed) value[i] = d.per_triangle[i];
  Deviation all;
  for (const double w : value) {
    all.max = std::max(all.max, w);
    all.triangles_over += w > over;
  }
  all.per_triangle = std::move(value);
  return all;
}

// Two significant digits, rounded up, for a bound that must really hold.
double round_up_2(double v) {
  const double e = std::pow(10.0, std::floor(std::log10(v)) - 1);
  return std::ceil(v / e) * e;
}

Box3 model_bounds(const model::Shape& shape, const MeshOptions& o) {
  return o.region.is_empty() ? field::bounds(shape) : o.region;
}

// The faces' sag, one-sided on convex and concave faces, balanced by moving the vertices off
// the surface (detail::balance_volume()); kept when it stays valid (as float, with `as_float`:
// the result is then rounded) and does not stray further than `limit` or the mesh before it
// (`deviation`, updated).
bool balance_in_place(const std::shared_ptr<const field::Tape>& tape, TriMesh& mesh, double limit,
                      double& deviation, const MeshOptions& options, unsigned threads,
                      bool as_float) {
  TriMesh balanced = detail::balance_volume(mesh, tape, options.region, std::max(limit, deviation),
                                            threads, options.cancel, as_float);
  const double dev = measure(tape, balanced, options.region, threads, options.cancel, HUGE_VAL,
                             false, kOutputLattice)
                         .max;
  // Where a crease the moves leave alone sets the largest deviation, rounding to float alone
  // changes it in the seventh digit: that much is not straying further.
  if (!(dev <= std::max(limit, deviation) * (1 + 1e-6)) || !validate(balanced).valid())
    return false;
  mesh = std::move(balanced);
  deviation = dev;
  return true;
}

}  // namespace

double default_tolerance(const Box3& bounds) {
  return bounds.is_bounded() ? bounds.size().maxCoeff() / 2000 : 0.0;
}

void check_tolerance(double tolerance, const Box3& bounds, const char* owner) {
  const double side = bounds.is_bounded() ? bounds.size().maxCoeff() : HUGE_VAL;
  if (std::isfinite(tolerance) && tolerance > 0 && tolerance <= side) return;
  throw_out_of_range(owner, "tolerance", tolerance,
                     std::isfinite(side)
                         ? "0 < tolerance <= " + format_number(side) + " mm (the model's size)"
                         : std::string("tolerance > 0 mm"));
}

double max_deviation(const model::Shape& shape, const TriMesh& mesh, const Box3& region,
                     int threads) {
  return measure(field::compile(shape), mesh, region, thread_count(threads), nullptr, HUGE_VAL,
                 false, kOutputLattice)
      .max;
}

TriMesh mesh_to_tolerance(const model::Shape& shape, double tolerance, const MeshOptions& options,
                          ToleranceStats* stats) {
  const Box3 bounds = model_bounds(shape, options);
  if (!bounds.is_bounded()) {
    MeshOptions probe = options;
    probe.tolerance = 0;
    return mesh_shape(shape, probe);  // throws the mesher's own message for the bounds
  }
  check_tolerance(tolerance, bounds, "mesh_to_tolerance");
  if (!(std::isfinite(options.resolution) && options.resolution >= 0)) {
    throw_out_of_range("mesh_to_tolerance", "resolution", options.resolution,
                       "0 (no cap) or a cell size > 0 mm");
  }
  const double side = bounds.size().maxCoeff();
  const unsigned threads = thread_count(options.threads);
  const std::shared_ptr<const field::Tape> tape = field::compile(shape);
  const auto progress = [&](double f) {
    if (options.progress) options.progress(f);
  };

  // A mesh whose vertices lie on a surface of curvature radius R strays about 0.35 h^2 / R
  // from it (measured: sphere r = 10, h = 0.094 and 0.55); R = side / 2 gives the first cell.
  double h = std::min(std::sqrt(tolerance * side / 2 / 0.35 * kUniformShare), side * kCoarsestCell);
  if (options.resolution > 0) h = std::min(h, options.resolution);
  MeshOptions uniform = options;
  uniform.tolerance = 0;
  // The decimation holds the mesh in OpenMesh: counted before anything is allocated.
  uniform.extra_bytes_per_triangle += kDecimateBytesPerTriangle;
  // Crease and corner triangles the sharpening pass left as chamfers get vertices on the
  // feature (clipped meshes keep theirs: their caps are not the field's surface).
  const bool repairable = options.sharp_features && options.region.is_empty();
  // A feature thinner than the cell falls between the grid points in some places and not in
  // others (a chain's bushings at 1/80 of its length lost 70 % of their volume, and nothing on
  // the mesh shows it): the cell is halved while the mesh at half of it has another volume.
  // Not on its pieces: bodies closer than 2 x tolerance may fuse (a bearing's balls and races,
  // 3 um apart, part only at cells of microns). Cells under 2 x tolerance sample every feature
  // the tolerance keeps.
  TriMesh first;  // the mesh at h, when the check made it
  for (int k = 0; k < kFeatureHalvings && h > 2 * tolerance; ++k) {
    TriMesh finer;
    try {
      uniform.resolution = h;
      if (first.empty()) first = mesh_shape(shape, uniform);
      uniform.resolution = h / 2;
      finer = mesh_shape(shape, uniform);
    } catch (const Error& e) {
      if (e.code() == ErrorCode::Cancelled) throw;
      break;  // too thin for h (the passes below retry finer) or too big for h / 2
    }
    const double v = signed_volume(first), vf = signed_volume(finer);
    const double allowed =
        std::max(kFeatureVolumeShare * std::abs(vf), 0.5 * surface_area(finer) * tolerance);
    if (std::abs(vf - v) <= allowed) break;
    h /= 2;
    first = std::move(finer);
  }
  const double first_h = h;

  TriMesh mesh, unrepaired;
  double dev = HUGE_VAL, cell = 0;
  int passes = 0, thin_retries = 0;
  for (; passes < kMaxPasses; ++passes) {
    uniform.resolution = h;
    const double from = 0.7 * passes / kMaxPasses, span = 0.7 / kMaxPasses;
    uniform.progress = [&](double f) { progress(from + span * f); };
    TriMesh next;
    try {
      if (h == first_h && !first.empty()) {
        next = std::move(first);
        first = TriMesh();
      } else {
        next = mesh_shape(shape, uniform);
      }
    } catch (const detail::MemoryRefusal& refusal) {
      if (dev <= tolerance) break;  // the last mesh is within the tolerance: coarsen it
      const double fit = refusal.finest_resolution();
      // 30 % spare: the square law is an estimate.
      const double finest = std::isfinite(dev)
                                ? round_up_2(1.3 * dev * (fit / cell) * (fit / cell))
                                : round_up_2(1.3 * tolerance * (fit / h) * (fit / h));
      throw Error(ErrorCode::InvalidParameter, "tolerance",
                  "mesh_to_tolerance: tolerance " + format_number(tolerance) +
                      " mm needs cells finer than " + format_number(fit) +
                      " mm, whose mesh would not fit the memory limit of " +
                      format_number(std::floor(double(options.memory_limit) / 1048576.0)) +
                      " MB; use tolerance >= " + format_number(std::max(finest, tolerance)));
    } catch (const Error& e) {
      // A part thinner than the cell everywhere falls between the grid points: finer, a few
      // times, without counting a pass.
      if (++thin_retries > kThinRetries ||
          std::string(e.what()).find("thinner than the cells") == std::string::npos)
        throw;
      h /= 2;
      --passes;
      continue;
    }
    Deviation d = measure(tape, next, options.region, threads, options.cancel,
                          kUniformShare * tolerance, repairable, kMeasureLattice, repairable);
    // Few triangles over: creases the mesher could not sharpen, whose error falls only
    // linearly with the cell; a finer mesh everywhere would not pay. Only those are repaired:
    // many over are not creases (a field far from a distance, a thin part), and repairs there
    // cost more than they mend (the bearing: 10x the time for the same deviation).
    const bool local = double(d.triangles_over) < kLocalFraction * double(next.triangles.size());
    unrepaired = TriMesh();
    if (repairable && local && !d.over.empty()) {
      // Kept: a repaired mesh whose every decimation fails the whole check is decimated
      // unrepaired instead.
      unrepaired = next;
      detail::repair_creases(
          next, d.over, tape,
          {.limit = kUniformShare * tolerance, .h = h, .cancel = options.cancel});
      d = measure_edit(tape, unrepaired, d, next, options.region, threads, options.cancel,
                       kUniformShare * tolerance);
    }
    mesh = std::move(next);
    dev = d.max;
    cell = h;
    if (dev <= kUniformShare * tolerance) {
      ++passes;
      break;
    }
    if (passes + 1 == kMaxPasses || local) {
      ++passes;
      break;
    }
    // Error ~ h^2: aim 15 % under the share, at most 2x finer (4x the triangles).
    h *= std::clamp(0.85 * std::sqrt(kUniformShare * tolerance / dev), 0.5, 0.8);
  }
  const std::size_t uniform_triangles = mesh.triangles.size();
  progress(0.7);

  FieldDistance distance(tape, options.region, local_cell(mesh));
  DecimateOptions d;
  d.surface_distance = [&](const Vec3& p) { return distance(p); };
  d.surface_distance_per_worker = [&, cell = local_cell(mesh)] {
    auto own = std::make_shared<FieldDistance>(tape, options.region, cell);
    return std::function<double(const Vec3&)>([own](const Vec3& p) { return (*own)(p); });
  };
  d.threads = int(threads);
  d.bound_surface_distance = true;
  d.cancel = options.cancel;
  // Decimation keeps the positions of the vertices it keeps. Rounded to float first (as STL and
  // 3MF store them), the exact checks of each collapse run on the coordinates that are written,
  // so no sliver collapses and no pair starts to cross when the file is written. A mesh that is
  // not valid as float (the mesher and the repairs check their edits rounded too) is not
  // decimated. The collapses are checked against their neighbourhood only: two sheets closer
  // than the tolerance (a thin blade, a tube's walls) can still be pushed through each other. The
  // result is checked whole; a failure decimates again within half the bound, and the certified
  // mesh itself is kept when no bound gives a valid one.
  const auto valid = [](const TriMesh& m) {
    if (!validate(m).valid()) return false;
    TriMesh f = m;
    detail::round_to_float(f);
    return validate(f).valid();
  };
  bool decimated = false;
  for (TriMesh* source : {&mesh, &unrepaired}) {
    if (source->triangles.empty()) continue;
    TriMesh rounded = *source;
    detail::round_to_float(rounded);
    if (!validate(rounded).valid()) continue;
    for (int attempt = 0; attempt < kDecimationAttempts && !decimated; ++attempt) {
      // 10 % spare for the points between the samples a collapse checks: the error of a flat
      // triangle over a smooth surface is quadratic, largest near the centroid, which is
      // checked. A mesh over the tolerance in places (met = false) is coarsened elsewhere: a
      // collapse next to a triangle already over it changes that triangle and is refused.
      d.max_error = 0.9 * tolerance / double(1 << attempt);
      TriMesh trial = rounded;
      decimate(trial, d);
      if (validate(trial).valid()) {
        mesh = std::move(trial);
        decimated = true;
      }
    }
    if (decimated) break;
  }
  unrepaired = TriMesh();
  progress(0.9);
  Deviation final_dev = measure(tape, mesh, options.region, threads, options.cancel, tolerance,
                                repairable, kOutputLattice);
  // Decimation leaves other neighbours around what the certified mesh's repair could not mend
  // (a vertex just off a crease, next to crease vertices): mended again there, kept if valid.
  // Only a few strays are mended (a tiny mesh may have them all over), and the index's cells
  // follow the decimated triangles' size: twice the median extent, at least the cell.
  if (repairable && !final_dev.over.empty() &&
      double(final_dev.over.size()) <=
          std::max(64.0, kLocalFraction * double(mesh.triangles.size()))) {
    TriMesh mended = mesh;
    std::vector<double> extent;
    extent.reserve(mesh.triangles.size());
    for (const Triangle& t : mesh.triangles) {
      const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
      extent.push_back((a.cwiseMax(b).cwiseMax(c) - a.cwiseMin(b).cwiseMin(c)).maxCoeff());
    }
    std::nth_element(extent.begin(), extent.begin() + std::ptrdiff_t(extent.size() / 2),
                     extent.end());
    const double index_cell = std::max(cell, 2 * extent[extent.size() / 2]);
    detail::repair_creases(
        mended, final_dev.over, tape,
        {.limit = 0.9 * tolerance, .h = cell, .index_cell = index_cell, .cancel = options.cancel});
    const Deviation d = measure(tape, mended, options.region, threads, options.cancel, tolerance,
                                false, kOutputLattice);
    const bool better = d.max < final_dev.max ||
                        (d.max <= final_dev.max && d.triangles_over < final_dev.triangles_over);
    if (better && mended.triangles.size() <= uniform_triangles && valid(mended)) {
      mesh = std::move(mended);
      final_dev = d;
    }
  }
  const bool balance =
      balance_in_place(tape, mesh, tolerance, final_dev.max, options, threads, true);
  progress(1.0);
  if (stats) {
    stats->tolerance = tolerance;
    stats->cell = cell;
    stats->passes = passes;
    stats->uniform_triangles = uniform_triangles;
    stats->triangles = mesh.triangles.size();
    stats->max_deviation = final_dev.max;
    stats->met = final_dev.max <= tolerance;
    stats->volume_balanced = balance;
  }
  return mesh;
}

bool balance_volume(const model::Shape& shape, TriMesh& mesh, double limit,
                    const MeshOptions& options) {
  const auto tape = field::compile(shape);
  const unsigned threads = thread_count(options.threads);
  double dev =
      measure(tape, mesh, options.region, threads, options.cancel, HUGE_VAL, false, kOutputLattice)
          .max;
  return balance_in_place(tape, mesh, limit, dev, options, threads, false);
}

}  // namespace frep::mesh
