// SPDX-License-Identifier: MIT
// Per-cell specialised tapes for runs of nearby gradient queries.
#include "frep/field/local_gradient_eval.hpp"

#include <cmath>

#include "frep/error.hpp"

namespace frep::field {
namespace {

// Instructions of the cached tapes before the cache starts again (about 50 MB a thread): a
// mesh's samples pass through each cell in a few runs.
constexpr std::size_t kMaxInstructions = std::size_t(1) << 21;
// Cell coordinates beyond this many cells from the origin are not cached (the key packs 21 bits
// per axis).
constexpr double kMaxIndex = double(1 << 20);
// A specialised tape is kept when at most this share of the instructions stays.
constexpr double kKeepRatio = 0.9;

// Whether a box's bounds can rewrite the tape beyond folding: only a choice (min, max, abs) or a
// step (floor, round, ...) that the bounds decide. A tape of none (a sphere) is never rewritten.
bool can_shrink(const Tape& t) {
  for (const Instruction& in : t.code) {
    switch (in.op) {
      case Op::Min:
      case Op::Max:
      case Op::Abs:
      case Op::Floor:
      case Op::Ceil:
      case Op::Round:
      case Op::Sign:
      case Op::Mod:
        return true;
      default:
        break;
    }
  }
  return false;
}

}  // namespace

LocalGradientEvaluator::LocalGradientEvaluator(std::shared_ptr<const Tape> tape, double cell)
    : tape_(std::move(tape)), cell_(cell), gradient_(tape_), interval_(tape_) {
  require(std::isfinite(cell) && cell > 0, "LocalGradientEvaluator", "cell", cell, "cell > 0 mm");
  can_shrink_ = can_shrink(*tape_);
}

double LocalGradientEvaluator::cell_for(const Box3& box) {
  const double side = box.is_empty() ? 0.0 : box.size().maxCoeff();
  return side > 0 && std::isfinite(side) ? side / 64 : 1.0;
}

const Tape& LocalGradientEvaluator::tape_for(const Vec3& p) {
  if (!can_shrink_) return *tape_;
  const Vec3 c = (p / cell_).array().floor();
  if (!(c.cwiseAbs().maxCoeff() < kMaxIndex)) return *tape_;  // far away, or not finite
  std::uint64_t key = 0;
  for (int i = 0; i < 3; ++i)
    key = (key << 21) | (std::uint64_t(std::int64_t(c[i]) + (1 << 20)) & ((1u << 21) - 1));
  if (last_ && key == last_key_) return *last_;
  auto it = cells_.find(key);
  if (it == cells_.end()) {
    if (cached_ > kMaxInstructions) {
      last_ = nullptr;  // it points into the cache
      cells_.clear();
      cached_ = 0;
    }
    auto t = std::make_unique<Tape>();
    // Widened by a few ulps: p / cell and the box's corners are rounded apart, so p may lie a
    // rounding outside [c, c + 1] * cell.
    const Vec3 lo = c * cell_, hi = (c + Vec3::Ones()) * cell_;
    const Vec3 pad = 1e-12 * (lo.cwiseAbs().cwiseMax(hi.cwiseAbs()) + Vec3::Constant(cell_));
    interval_.eval(Box3{lo - pad, hi + pad});
    if (!interval_.specialize(*t, kKeepRatio)) t.reset();
    cached_ += t ? t->size() : 1;
    it = cells_.emplace(key, std::move(t)).first;
  }
  last_key_ = key;
  last_ = it->second ? it->second.get() : tape_.get();
  return *last_;
}

ValueGradient LocalGradientEvaluator::eval(const Vec3& p) {
  return gradient_.eval(tape_for(p), p);
}

}  // namespace frep::field
