// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/metrics/quality_bounds.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt {

namespace {

void check_ratio(double c, const char* function) {
  if (!(c > 0.0 && c <= 1.0)) {
    throw InvalidArgument(std::string(function) +
                          ": the radius ratio c = alpha/beta must be in (0, 1], got " + std::to_string(c));
  }
}

// (2 sqrt(3) / x) sqrt(1 - (x/2)^2), defined for 0 < x <= 2.
double aspect_ratio_formula(double x) {
  return 2.0 * std::numbers::sqrt3 / x * std::sqrt(1.0 - 0.25 * x * x);
}

}  // namespace

double aspect_ratio_bound(double c) {
  check_ratio(c, "aspect_ratio_bound");
  return aspect_ratio_formula(c);
}

double min_angle_bound_degrees(double c) {
  check_ratio(c, "min_angle_bound_degrees");
  return std::asin(0.5 * c) * 180.0 / std::numbers::pi;
}

double max_angle_bound_degrees(double c) {
  check_ratio(c, "max_angle_bound_degrees");
  return 180.0 - 2.0 * min_angle_bound_degrees(c);
}

double paper_quoted_aspect_ratio(double c) {
  check_ratio(c, "paper_quoted_aspect_ratio");
  if (c < 0.5) return std::numeric_limits<double>::quiet_NaN();  // 1/c > 2: the formula is undefined
  return aspect_ratio_formula(1.0 / c);
}

}  // namespace hpdsmt
