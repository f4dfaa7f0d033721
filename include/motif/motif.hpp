// Umbrella header: everything in motif except collision/ (which needs FCL).
#pragma once

#include "motif/concepts/trajectory_cost.hpp"
#include "motif/core/check.hpp"
#include "motif/core/executor.hpp"
#include "motif/core/random.hpp"
#include "motif/core/status.hpp"
#include "motif/core/types.hpp"
#include "motif/costs/cost_map_2d.hpp"
#include "motif/smoothing/banded.hpp"
#include "motif/smoothing/control_cost.hpp"
#include "motif/smoothing/finite_difference.hpp"
#include "motif/smoothing/sampler.hpp"
#include "motif/trajopt/chomp.hpp"
#include "motif/trajopt/problem.hpp"
#include "motif/trajopt/result.hpp"
#include "motif/trajopt/stomp.hpp"
