// SPDX-License-Identifier: MIT
// Helical sweep of a 2D profile (springs, threads, the corkscrew's helix).
#pragma once

#include "frep/model/shape.hpp"

namespace frep::model {

/// Sweeps a profile along a right-handed helix about the z axis.
/// The profile is given in the half-plane y = 0 of the child `profile`: its x is the distance
/// from the axis, its z the height, both at angle 0. Each point of the profile climbs `pitch` mm
/// per turn; the sweep runs from angle 0 over `turns` turns, with flat ends in the half-planes
/// at its first and last angles. pitch > 0, turns > 0, and the profile must fit in x > 0 and
/// have a height (z extent) below the pitch, so windings do not touch.
Shape helical_sweep(const Shape& profile, double pitch, double turns);

}  // namespace frep::model
