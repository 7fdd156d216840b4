// SPDX-License-Identifier: MIT
// Umbrella header of the field layer.
#pragma once

#include "frep/field/batch_eval.hpp"
#include "frep/field/bounds.hpp"
#include "frep/field/gradient_eval.hpp"
#include "frep/field/interval_eval.hpp"
#include "frep/field/local_gradient_eval.hpp"
#include "frep/field/point_eval.hpp"
#include "frep/field/sampled_surface.hpp"
#include "frep/field/tape.hpp"
