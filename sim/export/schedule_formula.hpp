// flowlayer export — a wall's piecewise-linear schedule (dem::Schedule: omega(t) or v(t)) as
// an equal-style variable formula of LAMMPS and LIGGGHTS, in the variable `t` (setup time):
// only +, -, *, /, comparisons and parentheses, which both engines' formula parsers take.
//
//   value(t) = v_0 + sum_k s_k ((t > t_k)(t < t_k+1)(t - t_k) + (t >= t_k+1)(t_k+1 - t_k))
//              + sum_jumps (v_k+1 - v_k)(t >= t_k)
//   integral(t) = v_0 t + sum_k s_k I_k(t) + sum_jumps (v_k+1 - v_k)(t >= t_k)(t - t_k)
//
// with s_k the slope of segment k and I_k the integral from 0 of its clamped ramp.
#pragma once

#include "dem/walls.hpp"

#include <string>

namespace fl::sim::exporting {

/// The schedule's value at `t` as a formula ("0" for an empty schedule).
[[nodiscard]] std::string schedule_value_formula(const dem::Schedule& s, const std::string& t);
/// Its integral from 0 to `t` (t >= 0; the schedule's times must be >= 0, else
/// std::invalid_argument).
[[nodiscard]] std::string schedule_integral_formula(const dem::Schedule& s, const std::string& t);

}  // namespace fl::sim::exporting
